#pragma once
// State shared by the resolve_*.cc passes. Not for use outside analysis/.

#include <deque>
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
  /// Findings about another model's declarations, held back until every model is resolved.
  std::deque<std::pair<const ModelSymbol*, Diagnostic>> deferred;

  /// A finding in one model about the declarations of `about` (its parameters, outcomes or
  /// methods). It is reported only if `about` resolves without errors of its own: a misspelt or
  /// broken declaration is one finding where it is, not one more in every model that uses it
  /// (as clang stays silent about uses of an invalid declaration).
  Diagnostic& ReportAbout(const ModelSymbol& about, Code code, Span span, std::string message);
  /// Reports the held-back findings whose model has no errors of its own.
  void ReportDeferred();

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
