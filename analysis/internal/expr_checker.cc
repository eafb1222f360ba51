#include "analysis/internal/expr_checker.h"

#include "analysis/internal/closest_name.h"
#include "analysis/internal/fix_edits.h"
#include "frontend/lexer.h"

namespace lr::internal {

bool IsZeroLiteral(const ast::Expr& expr) {
  if (const auto* i = std::get_if<ast::IntLiteral>(&expr.node)) return i->value == 0;
  if (const auto* d = std::get_if<ast::DoubleLiteral>(&expr.node)) return d->value == 0.0;
  if (const auto* u = std::get_if<ast::UnaryExpr>(&expr.node)) {
    return u->op == ast::UnaryOp::kNegate && IsZeroLiteral(*u->operand);
  }
  return false;
}

Type ExprChecker::Check(const ast::Expr& expr, const ExprEnv& env) {
  using K = Type::Kind;
  return std::visit(
      [&](const auto& node) -> Type {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<T, ast::IntLiteral>) {
          return Type::Of(K::kInt);
        } else if constexpr (std::is_same_v<T, ast::DoubleLiteral>) {
          return Type::Of(K::kDouble);
        } else if constexpr (std::is_same_v<T, ast::QuantityLiteral>) {
          return node.unit ? Type::Quantity(node.unit->dimension) : Type::Error();
        } else if constexpr (std::is_same_v<T, ast::StringLiteral>) {
          return Type::Of(K::kString);
        } else if constexpr (std::is_same_v<T, ast::BoolLiteral>) {
          return Type::Of(K::kBoolean);
        } else if constexpr (std::is_same_v<T, ast::PoseRef>) {
          if (program_.poses != nullptr && !program_.poses->contains(node.name.name)) {
            Diagnostic& d = sink_.Report(Code::LR109, expr.span,
                                         "the workcell has no taught pose `" + node.name.name +
                                             "`");
            std::vector<std::string> names;
            for (const auto& [name, span] : *program_.poses) names.push_back(name);
            if (std::string best = ClosestName(node.name.name, names); !best.empty()) {
              d.help = "did you mean `@" + best + "`?";
              d.fix = RenameFix(expr.span, "@" + node.name.name, "@" + best);
              d.notes.push_back({"pose `" + best + "` is taught here", program_.poses->at(best)});
            } else if (!names.empty()) {
              // No near name: what the workcell does teach (the first few, in name order).
              constexpr std::size_t kListed = 8;
              std::string listed;
              for (std::size_t i = 0; i < names.size() && i < kListed; ++i) {
                listed += (i == 0 ? "`@" : ", `@") + names[i] + "`";
              }
              if (names.size() > kListed) listed += " and " + std::to_string(names.size() - kListed) + " more";
              d.notes.push_back({"the workcell teaches " + listed, Span{}});
            }
          }
          return Type::Of(K::kPose);
        } else if constexpr (std::is_same_v<T, ast::NameRef>) {
          if (!env.names_allowed) {
            sink_.Report(Code::LR105, expr.span,
                         "`" + node.name.name + "` cannot be used here: " +
                             env.names_forbidden_reason);
            return Type::Error();
          }
          for (const ParamInfo& param : env.params) {
            if (param.decl->name.name == node.name.name) {
              if (env.used_params) env.used_params->insert(node.name.name);
              return param.type;
            }
          }
          Diagnostic& d = sink_.Report(Code::LR105, expr.span,
                                       "unknown parameter `" + node.name.name + "` in " +
                                           env.where);
          std::vector<std::string> names;
          for (const ParamInfo& param : env.params) names.push_back(param.decl->name.name);
          if (std::string best = ClosestName(node.name.name, names); !best.empty()) {
            d.help = "did you mean `" + best + "`?";
            d.fix = RenameFix(expr.span, node.name.name, best);
          } else if (names.empty()) {
            d.notes.push_back({env.where + " has no parameters", Span{}});
          }
          return Type::Error();
        } else if constexpr (std::is_same_v<T, ast::MemberExpr>) {
          return CheckMember(expr, node, env);
        } else if constexpr (std::is_same_v<T, ast::UnaryExpr>) {
          return CheckUnary(expr, node, env);
        } else if constexpr (std::is_same_v<T, ast::BinaryExpr>) {
          return CheckBinary(expr, node, env);
        } else {
          return Type::Error();
        }
      },
      expr.node);
}

Type ExprChecker::CheckMember(const ast::Expr& expr, const ast::MemberExpr& member,
                              const ExprEnv& env) {
  const Type base = Check(*member.base, env);
  std::vector<Type> arguments;
  for (const ast::ExprPtr& argument : member.arguments) arguments.push_back(Check(*argument, env));
  if (base.is_error()) return Type::Error();
  if (base.kind != Type::Kind::kInterface) {
    sink_.Report(Code::LR106, member.member.span,
                 DescribeType(base) + " has no members; `" + member.member.name +
                     "` can only be called on an interface");
    return Type::Error();
  }
  const Program::MethodLookup found = program_.FindMethod(base.interface, member.member.name);
  if (found.method == nullptr) {
    Diagnostic& d = sink_.Report(Code::LR106, member.member.span,
                                 "interface `" + TypeName(base) + "` has no method `" +
                                     member.member.name + "`");
    // Among the methods a call with these arguments can call, when one is near; else the
    // nearest, whose argument count the help then names (no drop-in edit).
    const std::vector<std::string> all = program_.MethodNames(base.interface);
    std::vector<std::string> fitting;
    for (const std::string& name : all) {
      const Program::MethodLookup method = program_.FindMethod(base.interface, name);
      const bool fits = member.is_call ? method.method->params.size() == member.arguments.size()
                                       : method.method->params.empty();
      if (fits) fitting.push_back(name);
    }
    if (std::string best = ClosestName(member.member.name, fitting); !best.empty()) {
      // Interfaces have no fields: a name without arguments is a call without them.
      if (!member.is_call) best += "()";
      d.help = "did you mean `" + best + "`?";
      d.fix = RenameFix(member.member.span, member.member.name, best);
    } else if (std::string near = ClosestName(member.member.name, all); !near.empty()) {
      const std::size_t count = program_.FindMethod(base.interface, near).method->params.size();
      d.help = "did you mean `" + near + "`? It takes " + std::to_string(count) + " argument" +
               (count == 1 ? "" : "s");
    }
    d.notes.push_back({"interface `" + TypeName(base) + "` is declared here",
                       base.interface->decl->name.span});
    return Type::Error();
  }
  const MethodSignature* signature = program_.FindSignature(found.method);
  if (!member.is_call) {
    Diagnostic& d = sink_.Report(Code::LR106, member.member.span,
                                 "`" + member.member.name + "` is a method of `" +
                                     TypeName(base) + "`, not a field");
    if (found.method->params.empty()) {
      d.help = "call it: `" + member.member.name + "()`";
      d.fix =
          ReplaceFix(Span{member.member.span.file, member.member.span.end, member.member.span.end},
                     "()", "call it: `" + member.member.name + "()`");
    } else {
      d.help = "call it: `" + member.member.name + "(…)`";
    }
    return Type::Error();
  }
  if (env.calls) {
    env.calls->push_back(CallSite{&member, expr.span, found.interface, found.method,
                                  found.interface->robot_api});
  }
  if (signature == nullptr) return Type::Error();
  if (arguments.size() != signature->params.size()) {
    Diagnostic& d = sink_.Report(
        Code::LR305, expr.span,
        "`" + member.member.name + "` takes " + std::to_string(signature->params.size()) +
            " argument" + (signature->params.size() == 1 ? "" : "s") + ", but " +
            std::to_string(arguments.size()) + " " + (arguments.size() == 1 ? "is" : "are") +
            " given");
    d.notes.push_back({"`" + TypeName(base) + "." + member.member.name + "` is declared here",
                       found.method->span});
  } else {
    for (std::size_t i = 0; i < arguments.size(); ++i) {
      const ast::MethodParam& param = found.method->params[i];
      CheckAssignable(signature->params[i], arguments[i], *member.arguments[i], Code::LR305,
                      "argument `" + param.name.name + "` of `" + member.member.name + "`");
    }
  }
  return signature->result;
}

bool ExprChecker::CheckAssignable(const Type& target, const Type& value, const ast::Expr& expr,
                                  Code code, std::string_view what) {
  using K = Type::Kind;
  if (target.is_error() || value.is_error()) return true;
  if (target == value) return true;
  if (target.kind == K::kDouble && value.kind == K::kInt) return true;
  if (target.kind == K::kQuantity && value.is_numeric() && IsZeroLiteral(expr)) return true;
  if (target.kind == K::kInterface && value.kind == K::kInterface &&
      program_.Extends(value.interface, target.interface)) {
    return true;
  }
  const bool dimensions = (target.kind == K::kQuantity || target.is_numeric()) &&
                          (value.kind == K::kQuantity || value.is_numeric());
  if (dimensions && code != Code::LR305) code = Code::LR302;
  Diagnostic& d = sink_.Report(code, expr.span,
                               std::string(what) + " expects " + DescribeType(target) +
                                   ", found " + DescribeType(value));
  if (target.kind == K::kQuantity && value.is_numeric()) {
    if (const QuantityType* q = QuantityTypeOf(target.dimension)) {
      std::string units;
      for (const Unit& unit : AllUnits()) {
        if (unit.dimension == target.dimension) {
          units += units.empty() ? "" : ", ";
          units += "`" + std::string(unit.spelling) + "`";
        }
      }
      d.help = "a number needs a unit to be a `" + std::string(q->name) + "`: " + units;
    }
  }
  return false;
}

Type ExprChecker::CheckUnary(const ast::Expr& expr, const ast::UnaryExpr& unary,
                             const ExprEnv& env) {
  const Type operand = Check(*unary.operand, env);
  if (operand.is_error()) return operand;
  if (unary.op == ast::UnaryOp::kNot) {
    if (operand.kind != Type::Kind::kBoolean) {
      sink_.Report(Code::LR301, expr.span,
                   "`!` needs a boolean operand, found " + DescribeType(operand));
      return Type::Error();
    }
    return operand;
  }
  if (!operand.is_numeric() && operand.kind != Type::Kind::kQuantity) {
    sink_.Report(Code::LR301, expr.span,
                 "`-` needs a number or quantity, found " + DescribeType(operand));
    return Type::Error();
  }
  return operand;
}

Type ExprChecker::CheckBinary(const ast::Expr& expr, const ast::BinaryExpr& binary,
                              const ExprEnv& env) {
  using K = Type::Kind;
  const Type lhs = Check(*binary.lhs, env);
  const Type rhs = Check(*binary.rhs, env);
  if (lhs.is_error() || rhs.is_error()) return Type::Error();
  const std::string op = "`" + std::string(ast::Spelling(binary.op)) + "`";
  const bool lhs_measure = lhs.is_numeric() || lhs.kind == K::kQuantity;
  const bool rhs_measure = rhs.is_numeric() || rhs.kind == K::kQuantity;
  auto mismatch = [&](Code code, std::string message) {
    sink_.Report(code, expr.span, std::move(message));
    return Type::Error();
  };
  // A bare number stands for a quantity only when it is the literal 0.
  auto same_dimension = [&]() {
    if (lhs.kind == K::kQuantity && rhs.kind == K::kQuantity) return lhs.dimension == rhs.dimension;
    if (lhs.kind == K::kQuantity) return IsZeroLiteral(*binary.rhs);
    if (rhs.kind == K::kQuantity) return IsZeroLiteral(*binary.lhs);
    return true;
  };
  auto describe_pair = [&]() {
    auto side = [](const Type& t) {
      return t.is_numeric() ? "a number without a unit (" + DescribeType(t) + ")" : DescribeType(t);
    };
    return side(lhs) + " and " + side(rhs);
  };
  switch (binary.op) {
    case ast::BinaryOp::kOr:
    case ast::BinaryOp::kAnd:
      if (lhs.kind != K::kBoolean || rhs.kind != K::kBoolean) {
        const Type& bad = lhs.kind != K::kBoolean ? lhs : rhs;
        return mismatch(Code::LR301, op + " needs boolean operands, found " + DescribeType(bad));
      }
      return Type::Of(K::kBoolean);
    case ast::BinaryOp::kEqual:
    case ast::BinaryOp::kNotEqual:
      if (lhs_measure && rhs_measure) {
        if (!same_dimension()) {
          return mismatch(Code::LR302, "cannot compare " + describe_pair() + " with " + op);
        }
        return Type::Of(K::kBoolean);
      }
      if (lhs.kind != rhs.kind || lhs.interface != rhs.interface) {
        return mismatch(Code::LR301, "cannot compare " + describe_pair() + " with " + op);
      }
      return Type::Of(K::kBoolean);
    case ast::BinaryOp::kLess:
    case ast::BinaryOp::kLessEqual:
    case ast::BinaryOp::kGreater:
    case ast::BinaryOp::kGreaterEqual:
      if (!lhs_measure || !rhs_measure) {
        return mismatch(Code::LR301, op + " compares numbers or quantities, found " +
                                         describe_pair());
      }
      if (!same_dimension()) {
        return mismatch(Code::LR302, "cannot compare " + describe_pair() + " with " + op);
      }
      return Type::Of(K::kBoolean);
    case ast::BinaryOp::kAdd:
    case ast::BinaryOp::kSubtract:
      if (lhs.kind == K::kString && rhs.kind == K::kString && binary.op == ast::BinaryOp::kAdd) {
        return lhs;
      }
      if (!lhs_measure || !rhs_measure) {
        return mismatch(Code::LR301, op + " needs numbers or quantities, found " +
                                         describe_pair());
      }
      if (!same_dimension()) {
        return mismatch(Code::LR302, "cannot " +
                                         std::string(binary.op == ast::BinaryOp::kAdd
                                                         ? "add "
                                                         : "subtract ") +
                                         describe_pair() + ": their dimensions differ");
      }
      if (lhs.kind == K::kQuantity) return lhs;
      if (rhs.kind == K::kQuantity) return rhs;
      return lhs.kind == K::kDouble || rhs.kind == K::kDouble ? Type::Of(K::kDouble)
                                                              : Type::Of(K::kInt);
    case ast::BinaryOp::kMultiply:
    case ast::BinaryOp::kDivide: {
      if (!lhs_measure || !rhs_measure) {
        return mismatch(Code::LR301, op + " needs numbers or quantities, found " +
                                         describe_pair());
      }
      if (lhs.kind != K::kQuantity && rhs.kind != K::kQuantity) {
        return lhs.kind == K::kDouble || rhs.kind == K::kDouble ? Type::Of(K::kDouble)
                                                                : Type::Of(K::kInt);
      }
      const Dimension a = lhs.kind == K::kQuantity ? lhs.dimension : Dimension::None();
      const Dimension b = rhs.kind == K::kQuantity ? rhs.dimension : Dimension::None();
      return Type::Quantity(binary.op == ast::BinaryOp::kMultiply ? a * b : a / b);
    }
  }
  return Type::Error();
}

}  // namespace lr::internal
