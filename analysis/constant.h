#pragma once
/// The value of a constant expression (literals and arithmetic) in SI units: workcell values,
/// `duration` clauses. nullopt when the expression is not constant or divides by zero.

#include <optional>

#include "frontend/ast.h"

namespace lr {

std::optional<double> ConstantValue(const ast::Expr* expr);

}  // namespace lr
