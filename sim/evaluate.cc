#include <cmath>
#include <cstdio>

#include "sim/internal/value.h"

namespace lr::sim {
namespace {

Value Compare(ast::BinaryOp op, const Value& l, const Value& r) {
  if (!l.known() || !r.known()) return Value::Unknown();
  if (l.kind == Value::Kind::kNumber && r.kind == Value::Kind::kNumber) {
    switch (op) {
      case ast::BinaryOp::kEqual: return Value::Bool(l.number == r.number);
      case ast::BinaryOp::kNotEqual: return Value::Bool(l.number != r.number);
      case ast::BinaryOp::kLess: return Value::Bool(l.number < r.number);
      case ast::BinaryOp::kLessEqual: return Value::Bool(l.number <= r.number);
      case ast::BinaryOp::kGreater: return Value::Bool(l.number > r.number);
      case ast::BinaryOp::kGreaterEqual: return Value::Bool(l.number >= r.number);
      default: return Value::Unknown();
    }
  }
  if (op == ast::BinaryOp::kEqual || op == ast::BinaryOp::kNotEqual) {
    const bool equal = l.kind == r.kind && l.boolean == r.boolean && l.text == r.text;
    return Value::Bool(op == ast::BinaryOp::kEqual ? equal : !equal);
  }
  return Value::Unknown();
}

Value Arithmetic(ast::BinaryOp op, const Value& l, const Value& r) {
  if (l.kind != Value::Kind::kNumber || r.kind != Value::Kind::kNumber) return Value::Unknown();
  switch (op) {
    case ast::BinaryOp::kAdd: return Value::Number(l.number + r.number);
    case ast::BinaryOp::kSubtract: return Value::Number(l.number - r.number);
    case ast::BinaryOp::kMultiply: return Value::Number(l.number * r.number);
    case ast::BinaryOp::kDivide:
      if (r.number == 0) return Value::Unknown();
      return Value::Number(l.number / r.number);
    default: return Value::Unknown();
  }
}

const CallSite* FindCall(const ModelInfo& info, const ast::MemberExpr& call) {
  for (const CallSite& site : info.rule_calls) {
    if (site.call == &call) return &site;
  }
  for (const CallSite& site : info.execution_calls) {
    if (site.call == &call) return &site;
  }
  return nullptr;
}

}  // namespace

std::string Describe(const Value& value) {
  char buffer[64];
  switch (value.kind) {
    case Value::Kind::kUnknown: return "unknown";
    case Value::Kind::kBool: return value.boolean ? "true" : "false";
    case Value::Kind::kNumber:
      std::snprintf(buffer, sizeof buffer, "%g", value.number);
      return buffer;
    case Value::Kind::kString: return "\"" + value.text + "\"";
    case Value::Kind::kPose: return "@" + value.text;
    case Value::Kind::kDevice: return value.text;
  }
  return "unknown";
}

Value Evaluate(const ast::Expr& expr, const Scope& scope) {
  return std::visit(
      [&](const auto& node) -> Value {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<T, ast::IntLiteral>) {
          return Value::Number(static_cast<double>(node.value));
        } else if constexpr (std::is_same_v<T, ast::DoubleLiteral>) {
          return Value::Number(node.value);
        } else if constexpr (std::is_same_v<T, ast::QuantityLiteral>) {
          if (node.unit == nullptr) return Value::Unknown();
          return Value::Number(node.value_in_si);
        } else if constexpr (std::is_same_v<T, ast::StringLiteral>) {
          return Value{Value::Kind::kString, false, 0, node.value, {}};
        } else if constexpr (std::is_same_v<T, ast::BoolLiteral>) {
          return Value::Bool(node.value);
        } else if constexpr (std::is_same_v<T, ast::PoseRef>) {
          return Value{Value::Kind::kPose, false, 0, node.name.name, expr.span};
        } else if constexpr (std::is_same_v<T, ast::NameRef>) {
          if (scope.info == nullptr || scope.params == nullptr) return Value::Unknown();
          for (std::size_t p = 0; p < scope.info->params.size() && p < scope.params->size(); ++p) {
            if (scope.info->params[p].decl->name.name == node.name.name) return (*scope.params)[p];
          }
          return Value::Unknown();
        } else if constexpr (std::is_same_v<T, ast::MemberExpr>) {
          if (!node.is_call || scope.info == nullptr || !scope.sensor) return Value::Unknown();
          const CallSite* site = FindCall(*scope.info, node);
          if (site == nullptr || !site->method->stereotypes.Has("sensor")) return Value::Unknown();
          const Value receiver = Evaluate(*node.base, scope);
          std::vector<Value> args;
          for (const auto& argument : node.arguments) args.push_back(Evaluate(*argument, scope));
          return scope.sensor(*site, receiver, args);
        } else if constexpr (std::is_same_v<T, ast::UnaryExpr>) {
          const Value operand = Evaluate(*node.operand, scope);
          if (node.op == ast::UnaryOp::kNot) {
            return operand.kind == Value::Kind::kBool ? Value::Bool(!operand.boolean)
                                                      : Value::Unknown();
          }
          return operand.kind == Value::Kind::kNumber ? Value::Number(-operand.number)
                                                      : Value::Unknown();
        } else if constexpr (std::is_same_v<T, ast::BinaryExpr>) {
          const Value l = Evaluate(*node.lhs, scope);
          // Kleene logic: false && x is false and true || x is true even when x is unknown.
          if (node.op == ast::BinaryOp::kAnd || node.op == ast::BinaryOp::kOr) {
            const bool is_and = node.op == ast::BinaryOp::kAnd;
            if (is_and ? l.is_false() : l.is_true()) return l;
            const Value r = Evaluate(*node.rhs, scope);
            if (is_and ? r.is_false() : r.is_true()) return r;
            if (l.kind == Value::Kind::kBool && r.kind == Value::Kind::kBool) return r;
            return Value::Unknown();
          }
          const Value r = Evaluate(*node.rhs, scope);
          if (node.op == ast::BinaryOp::kAdd || node.op == ast::BinaryOp::kSubtract ||
              node.op == ast::BinaryOp::kMultiply || node.op == ast::BinaryOp::kDivide) {
            return Arithmetic(node.op, l, r);
          }
          return Compare(node.op, l, r);
        } else {
          return Value::Unknown();
        }
      },
      expr.node);
}

}  // namespace lr::sim
