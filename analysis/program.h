#pragma once
/// The resolved program: every model with its parameters typed, its outcomes listed, its nodes
/// bound to models and every method call bound to the interface method it calls. Produced once
/// by Resolve (resolve.h) and shared by every later analysis.

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "analysis/types.h"
#include "frontend/ast.h"
#include "frontend/loader.h"
#include "frontend/symbol_table.h"
#include "frontend/workcell_value.h"

namespace lr {

struct ParamInfo {
  const ast::ParameterDecl* decl;
  Type type;
};

struct MethodSignature {
  std::vector<Type> params;
  Type result;
};

/// One call `receiver.method(args)` found in an action, with what it resolved to.
struct CallSite {
  const ast::MemberExpr* call;
  Span span;
  const InterfaceSymbol* interface;  // where the method is declared
  const ast::Method* method;
  bool robot_api;
};

struct ModelInfo {
  const ModelSymbol* symbol = nullptr;
  std::vector<ParamInfo> params;       // actions and nets
  std::vector<std::string> outcomes;   // exits of an action, declared outcomes of a net
  // Nets: the model of each node (parallel to ast::Net::nodes), nullptr when unresolved.
  std::vector<const ModelSymbol*> node_models;
  // Nets: the node each transition's target names (parallel to ast::Net::transitions), and the
  // node each transition source names (the sources of all transitions, in order), as indices
  // into ast::Net::nodes, -1 for an outcome or an unknown name. Resolution looks every name up
  // once; the net analyses use these instead of looking the names up again.
  std::vector<int> target_nodes;
  std::vector<int> source_nodes;
  // Actions: the calls in the execution block and in the entry/exit rules.
  std::vector<CallSite> execution_calls;
  std::vector<CallSite> rule_calls;

  const ParamInfo* FindParam(std::string_view name) const;
  bool HasOutcome(std::string_view name) const;
};

class Program {
 public:
  Program(const ModelSet& models, const SymbolTable& symbols);

  const ModelSet& models() const { return models_; }
  const SymbolTable& symbols() const { return symbols_; }
  ModelInfo& info(const ModelSymbol* symbol) { return infos_[IndexOf(symbol)]; }
  const ModelInfo& info(const ModelSymbol* symbol) const { return infos_[IndexOf(symbol)]; }
  const std::vector<ModelInfo>& infos() const { return infos_; }

  /// The resolved base interfaces of an interface (`extends`).
  std::vector<const InterfaceSymbol*>& bases(const InterfaceSymbol* interface) {
    return bases_[interface];
  }
  /// The resolved bases of `interface`, empty when it extends nothing.
  const std::vector<const InterfaceSymbol*>& BasesOf(const InterfaceSymbol* interface) const {
    static const std::vector<const InterfaceSymbol*> kNone;
    auto it = bases_.find(interface);
    return it == bases_.end() ? kNone : it->second;
  }
  MethodSignature& signature(const ast::Method* method) { return signatures_[method]; }
  const MethodSignature* FindSignature(const ast::Method* method) const;

  struct MethodLookup {
    const InterfaceSymbol* interface = nullptr;
    const ast::Method* method = nullptr;
  };
  /// `name` declared in `interface` or any interface it extends (breadth first, cycle-safe).
  MethodLookup FindMethod(const InterfaceSymbol* interface, std::string_view name) const;
  /// Every method name available on `interface`, for suggestions.
  std::vector<std::string> MethodNames(const InterfaceSymbol* interface) const;
  bool Extends(const InterfaceSymbol* derived, const InterfaceSymbol* base) const;

  /// The models each model's file resolved a name to (symbol indices, sorted, unique), parallel
  /// to infos(): what a model's findings may depend on besides its own file.
  std::vector<std::vector<std::uint32_t>>& uses() { return uses_; }
  const std::vector<std::vector<std::uint32_t>>& uses() const { return uses_; }

  /// Takes over from `previous` what Resolve found for every model whose `redo` entry is false:
  /// its info and uses, for a class diagram its interfaces' bases and its methods' signatures,
  /// and for a workcell its resolved value, with the symbols moved to this program's. `previous` must have a symbol table
  /// with the same declarations (SymbolTable::SameDeclarations), and a model that is not redone
  /// must have the same syntax tree in both and use no model whose tree changed.
  void AdoptResolved(const Program& previous, const std::vector<bool>& redo);

  /// Taught poses of the workcell given with `--workcell`, for LR109; null without one.
  const std::map<std::string, Span>* poses = nullptr;

  /// Every loaded workcell resolved once into SI values and handles, by its model; what
  /// verification, the simulation and the reports read instead of the workcell's syntax tree.
  std::map<const ModelSymbol*, WorkcellValue> workcells;

 private:
  std::size_t IndexOf(const ModelSymbol* symbol) const {
    return static_cast<std::size_t>(symbol - symbols_.models().data());
  }
  const ModelSet& models_;
  const SymbolTable& symbols_;
  std::vector<ModelInfo> infos_;
  std::vector<std::vector<std::uint32_t>> uses_;
  std::map<const InterfaceSymbol*, std::vector<const InterfaceSymbol*>> bases_;
  std::map<const ast::Method*, MethodSignature> signatures_;
};

}  // namespace lr
