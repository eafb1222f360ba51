#pragma once
/// The symbol table: every model of a run by qualified name, every package, and every interface
/// of every class diagram. Built once after loading; name lookup from inside a file (imports,
/// same-package visibility) builds on it in analysis/scope.h.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frontend/ast.h"
#include "frontend/diagnostic.h"
#include "frontend/loader.h"

namespace lr {

struct ModelSymbol {
  std::string qualified_name;  // "assembly.screwing.Spin"
  std::string package;         // "assembly.screwing"
  std::string name;            // "Spin"
  ast::ModelKind kind;
  std::size_t file_index;      // into ModelSet::files
  const ast::ModelFile* file;
};

struct InterfaceSymbol {
  std::string qualified_name;  // "lbr.LBR.Arm"
  const ast::Interface* decl;
  const ModelSymbol* diagram;
  bool robot_api;  // declared in a `<<robot>>` class diagram
};

class SymbolTable {
 public:
  /// Indexes `models`; reports LR102 for two models with one qualified name and for models or
  /// interfaces that redefine a built-in type.
  static SymbolTable Build(const ModelSet& models, DiagnosticSink& sink);

  /// The table of `models` when only the files at `changed` (indices into models.files) differ
  /// from those `previous` was built from: `previous` with the changed files' trees, its
  /// indexes shared, and the LR102s about built-in names in the changed files reported. nullopt
  /// when a changed file does not declare exactly what it declared before (its model's name and
  /// kind, its interfaces in order, robot API or not): then Build. The caller makes sure that
  /// no finding of `previous`'s Build involves a changed file (a model defined twice).
  static std::optional<SymbolTable> Update(const SymbolTable& previous, const ModelSet& models,
                                           const std::vector<std::size_t>& changed,
                                           DiagnosticSink& sink);

  const ModelSymbol* FindModel(std::string_view qualified_name) const;
  /// Models declared in exactly this package (not sub-packages), in name order.
  std::vector<const ModelSymbol*> ModelsInPackage(std::string_view package) const;
  /// True if the package has models or sub-packages with models.
  bool PackageExists(std::string_view package) const;
  const InterfaceSymbol* FindInterface(std::string_view qualified_name) const;
  /// The interfaces of one class diagram, in declaration order.
  std::vector<const InterfaceSymbol*> InterfacesOf(const ModelSymbol& diagram) const;
  const std::vector<ModelSymbol>& models() const { return models_; }
  const std::vector<InterfaceSymbol>& interfaces() const { return interfaces_; }
  /// True when `other` declares the same models (names, kinds, files) and interfaces (names,
  /// diagrams, robot API or not) in the same order, so that a symbol of one stands for the
  /// symbol at the same index of the other; their syntax trees may differ.
  bool SameDeclarations(const SymbolTable& other) const;
  /// The symbol of the model in `file_index`, if it has one.
  const ModelSymbol* ModelOfFile(std::size_t file_index) const;
  /// Qualified names of all models, for "did you mean" suggestions.
  std::vector<std::string_view> AllModelNames() const;

 private:
  std::vector<ModelSymbol> models_;
  std::vector<InterfaceSymbol> interfaces_;
  // The name indexes depend only on the declarations: tables with the same declarations (an
  // update after an edit) share them instead of building them again.
  struct Indexes {
    std::map<std::string, std::size_t, std::less<>> models;
    std::map<std::string, std::size_t, std::less<>> interfaces;
    std::map<std::string, std::vector<std::size_t>, std::less<>> packages;
    std::vector<std::size_t> model_of_file;
  };
  std::shared_ptr<const Indexes> indexes_ = std::make_shared<const Indexes>();
};

/// `Pose`, the quantity types: visible everywhere, never redefined.
bool IsBuiltinTypeName(std::string_view name);

}  // namespace lr
