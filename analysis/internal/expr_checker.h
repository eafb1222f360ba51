#pragma once
// Types and resolves expressions: names (LR105), members (LR106), taught poses (LR109), operator
// types and dimensions (LR301, LR302), call arguments (LR305). Not for use outside analysis/.

#include <span>
#include <string>
#include <vector>

#include "analysis/program.h"
#include "analysis/scope.h"
#include "frontend/diagnostic.h"

namespace lr::internal {

/// What an expression may see.
struct ExprEnv {
  std::span<const ParamInfo> params;
  std::string where;           // "action `Spin`", for messages
  bool names_allowed = true;
  std::string names_forbidden_reason;  // why names are not allowed (defaults)
  std::vector<CallSite>* calls = nullptr;  // calls are recorded here when non-null
  std::set<std::string>* used_params = nullptr;
};

class ExprChecker {
 public:
  ExprChecker(Program& program, DiagnosticSink& sink) : program_(program), sink_(sink) {}

  Type Check(const ast::Expr& expr, const ExprEnv& env);

  /// Checks that a value of type `value` (from `expr`) can be stored where `target` is
  /// expected; reports `code` otherwise (LR301/LR302, or LR305 for call arguments) with
  /// `what` naming the place ("parameter `speed`").
  bool CheckAssignable(const Type& target, const Type& value, const ast::Expr& expr, Code code,
                       std::string_view what);

 private:
  Type CheckMember(const ast::Expr& expr, const ast::MemberExpr& member, const ExprEnv& env);
  Type CheckUnary(const ast::Expr& expr, const ast::UnaryExpr& unary, const ExprEnv& env);
  Type CheckBinary(const ast::Expr& expr, const ast::BinaryExpr& binary, const ExprEnv& env);

  Program& program_;
  DiagnosticSink& sink_;
};

/// True for the literal `0` (or `0.0`): the only bare number accepted as a quantity.
bool IsZeroLiteral(const ast::Expr& expr);

}  // namespace lr::internal
