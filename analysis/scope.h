#pragma once
/// Name lookup from inside one file: the models of its own package, its single imports and its
/// wildcard imports (docs/language.md, Files, packages and imports), and the interfaces of the
/// class diagrams visible through them. Like Java: a single import shadows the own package,
/// which shadows wildcard imports; two wildcard imports providing one name make it ambiguous
/// (LR103). Tracks which imports are used, for LR108.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "frontend/ast.h"
#include "frontend/diagnostic.h"
#include "frontend/symbol_table.h"

namespace lr {

class FileScope {
 public:
  /// Resolves the imports of `file` (LR107 for missing ones, LR103 for two single imports of one
  /// simple name). `text` is the file's source, for the edits of fixes (none when empty).
  FileScope(const SymbolTable& symbols, const ast::ModelFile& file, const ModelSymbol* self,
            DiagnosticSink& sink, std::string_view text = {});

  /// A model by simple or qualified name. Reports LR101 (unresolved, with a suggestion) or
  /// LR103 (ambiguous) at `name` and returns nullptr then.
  const ModelSymbol* ResolveModel(const ast::QualifiedName& name, std::string_view what);
  /// An interface by simple name (`Arm`), by diagram-qualified name (`LBR.Arm`) or fully
  /// qualified (`lbr.LBR.Arm`). Reports LR101/LR103 and returns nullptr when not found.
  const InterfaceSymbol* ResolveInterface(const ast::QualifiedName& name);
  /// Looks up without reporting.
  const InterfaceSymbol* FindInterface(const ast::QualifiedName& name);

  /// LR108 for every import nothing resolved through.
  void ReportUnusedImports();

  /// The models (by index in the symbol table) that a lookup of this file has resolved to, a
  /// class diagram for each of its interfaces, in no particular order and possibly repeated:
  /// what the file's findings can depend on besides its own text (a re-check after an edit
  /// re-resolves the files that used the edited one).
  const std::vector<std::uint32_t>& used_models() const { return used_models_; }

  const SymbolTable& symbols() const { return symbols_; }

 private:
  struct ImportState {
    const ast::Import* import;
    bool valid = false;
    bool used = false;
    const ModelSymbol* model = nullptr;  // single import
  };
  struct Candidate {
    const ModelSymbol* model;
    ImportState* via;  // nullptr: own package or qualified
  };
  const ModelSymbol* ResolveModelUnrecorded(const ast::QualifiedName& name, std::string_view what);
  const InterfaceSymbol* ResolveInterfaceUnrecorded(const ast::QualifiedName& name);
  const InterfaceSymbol* FindInterfaceUnrecorded(const ast::QualifiedName& name);
  void Record(const ModelSymbol* model);
  std::vector<Candidate> ModelCandidates(std::string_view simple_name);
  std::vector<const InterfaceSymbol*> InterfaceCandidates(std::string_view simple_name,
                                                          std::vector<ImportState*>& via);
  std::string Suggest(std::string_view name) const;
  /// The closest interface name to `name` (simple or qualified), or "".
  std::string SuggestInterface(std::string_view name) const;
  /// The fix adding `import NAME;` as a line after the imports (or the package line).
  std::optional<Fix> AddImportFix(const std::string& name) const;
  /// The interfaces of that simple name in all class diagrams.
  std::vector<const InterfaceSymbol*> InterfacesNamed(std::string_view simple) const;
  /// True when `simple` names exactly one interface here (marks no import used).
  bool VisibleInterface(std::string_view simple);
  /// False when `name` was already reported unresolved in this file: one finding per name.
  bool FirstUnresolved(const std::string& name) { return unresolved_.insert(name).second; }

  const SymbolTable& symbols_;
  DiagnosticSink& sink_;
  std::string package_;
  const ModelSymbol* self_ = nullptr;
  const ast::ModelFile& file_;
  std::string_view text_;
  std::vector<ImportState> imports_;
  std::set<std::string> unresolved_;  // names already reported LR101 in this file
  std::vector<std::uint32_t> used_models_;
};

}  // namespace lr
