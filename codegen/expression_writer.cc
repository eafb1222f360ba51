#include "codegen/expression_writer.h"

#include "codegen/literals.h"

namespace lr {

std::string WriteExpr(const ast::Expr& expr, const ExprScope& scope, const ExprSpelling& spelling) {
  return std::visit(
      [&](const auto& node) -> std::string {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<T, ast::IntLiteral>) {
          return spelling.integer(node.value);
        } else if constexpr (std::is_same_v<T, ast::DoubleLiteral>) {
          return Number(node.value);
        } else if constexpr (std::is_same_v<T, ast::QuantityLiteral>) {
          return Number(node.value_in_si);
        } else if constexpr (std::is_same_v<T, ast::StringLiteral>) {
          return spelling.string(node.value);
        } else if constexpr (std::is_same_v<T, ast::BoolLiteral>) {
          return node.value ? "true" : "false";
        } else if constexpr (std::is_same_v<T, ast::PoseRef>) {
          return spelling.pose(node.name.name);
        } else if constexpr (std::is_same_v<T, ast::NameRef>) {
          if (scope.members != nullptr) {
            if (auto it = scope.members->find(node.name.name); it != scope.members->end()) return it->second;
          }
          return "0.0";
        } else if constexpr (std::is_same_v<T, ast::MemberExpr>) {
          const CallSite* site = nullptr;
          if (scope.info != nullptr) {
            for (const auto* calls : {&scope.info->execution_calls, &scope.info->rule_calls}) {
              for (const CallSite& c : *calls) {
                if (c.call == &node) site = &c;
              }
            }
          }
          if (site == nullptr || !site->robot_api || !node.is_call) return "false";
          std::string out = spelling.call(WriteExpr(*node.base, scope, spelling), node.member.name) + "(";
          for (std::size_t a = 0; a < node.arguments.size(); ++a) {
            out += (a ? ", " : "") + WriteExpr(*node.arguments[a], scope, spelling);
          }
          return out + ")";
        } else if constexpr (std::is_same_v<T, ast::UnaryExpr>) {
          return std::string(node.op == ast::UnaryOp::kNot ? "!" : "-") + "(" +
                 WriteExpr(*node.operand, scope, spelling) + ")";
        } else if constexpr (std::is_same_v<T, ast::BinaryExpr>) {
          return "(" + WriteExpr(*node.lhs, scope, spelling) + " " + std::string(Spelling(node.op)) + " " +
                 WriteExpr(*node.rhs, scope, spelling) + ")";
        } else {
          return "false";
        }
      },
      expr.node);
}

}  // namespace lr
