#pragma once
/// Expressions of actions and transitions in the C-like targets (C++, Java): the operators and
/// their parentheses are common; literals and robot API calls are spelled per target.

#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "analysis/program.h"

namespace lr {

/// What an expression can name: the parameters of its model, as the target's member names.
struct ExprScope {
  const ModelInfo* info = nullptr;
  const std::map<std::string, std::string>* members = nullptr;
};

struct ExprSpelling {
  std::function<std::string(std::int64_t value)> integer;
  std::function<std::string(const std::string& value)> string;  // a string value
  std::function<std::string(const std::string& name)> pose;     // a taught pose by name
  /// A robot API call up to its argument list: `(arm)->moveTo`, `arm.moveTo`.
  std::function<std::string(const std::string& receiver, const std::string& method)> call;
};

/// The expression in the target's syntax. What a target cannot express (a call that is not a
/// robot API call, a name that is no parameter) cannot reach it: the models were checked.
std::string WriteExpr(const ast::Expr& expr, const ExprScope& scope, const ExprSpelling& spelling);

}  // namespace lr
