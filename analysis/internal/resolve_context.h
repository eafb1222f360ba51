#pragma once
// State shared by the resolve_*.cc passes. Not for use outside analysis/.

#include <memory>
#include <vector>

#include "analysis/internal/expr_checker.h"
#include "analysis/program.h"
#include "analysis/scope.h"

namespace lr::internal {

struct ResolveContext {
  Program& program;
  DiagnosticSink& sink;
  ExprChecker checker;
  std::vector<std::unique_ptr<FileScope>> scopes;  // one per loaded file (null: no model)

  Type ResolveType(const ast::TypeRef& type, FileScope& scope);
  /// Parameters of a model: types resolved, duplicates reported (LR102), defaults checked.
  std::vector<ParamInfo> ResolveParameters(const ast::ParameterBlock& block, FileScope& scope,
                                           bool robot_api_allowed, std::string_view where);
};

void ResolveClassDiagramSignatures(ResolveContext& context, const ModelSymbol& model);
void ResolveClassDiagramBases(ResolveContext& context, const ModelSymbol& model);
void ResolveActionInterface(ResolveContext& context, const ModelSymbol& model);
void ResolveNetInterface(ResolveContext& context, const ModelSymbol& model);
void CheckActionBody(ResolveContext& context, const ModelSymbol& model);
void CheckNetBody(ResolveContext& context, const ModelSymbol& model);
void CheckWorkcell(ResolveContext& context, const ModelSymbol& model);

}  // namespace lr::internal
