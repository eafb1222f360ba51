#include "analysis/constant.h"

namespace lr {

std::optional<double> ConstantValue(const ast::Expr* expr) {
  if (expr == nullptr) return std::nullopt;
  if (const auto* q = std::get_if<ast::QuantityLiteral>(&expr->node)) {
    if (q->unit == nullptr) return std::nullopt;
    return q->value_in_si;
  }
  if (const auto* i = std::get_if<ast::IntLiteral>(&expr->node)) return static_cast<double>(i->value);
  if (const auto* d = std::get_if<ast::DoubleLiteral>(&expr->node)) return d->value;
  if (const auto* u = std::get_if<ast::UnaryExpr>(&expr->node)) {
    const auto value = ConstantValue(u->operand.get());
    if (!value || u->op != ast::UnaryOp::kNegate) return std::nullopt;
    return -*value;
  }
  if (const auto* b = std::get_if<ast::BinaryExpr>(&expr->node)) {
    const auto l = ConstantValue(b->lhs.get());
    const auto r = ConstantValue(b->rhs.get());
    if (!l || !r) return std::nullopt;
    switch (b->op) {
      case ast::BinaryOp::kAdd: return *l + *r;
      case ast::BinaryOp::kSubtract: return *l - *r;
      case ast::BinaryOp::kMultiply: return *l * *r;
      case ast::BinaryOp::kDivide: return *r == 0 ? std::nullopt : std::optional<double>(*l / *r);
      default: return std::nullopt;
    }
  }
  return std::nullopt;
}

}  // namespace lr
