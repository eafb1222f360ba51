// Expressions (docs/language.md, Expressions). Every level counts towards one nesting budget, so that neither
// 100,000 parentheses nor a 100,000-term sum can overflow the stack here or in later passes
// (which recurse over the tree).
#include "frontend/internal/parser_impl.h"

namespace lr::internal {

ast::ExprPtr Parser::MakeError(Span span) {
  auto expr = std::make_unique<ast::Expr>();
  expr->node = ast::ErrorExpr{};
  expr->span = span;
  return expr;
}

bool Parser::EnterNesting() {
  if (depth_ < kMaxNestingDepth) {
    ++depth_;
    return true;
  }
  if (!panic_) {
    panic_ = true;
    sink_.Report(Code::LR003, current_.span,
                 "nesting too deep: the expression has more than " +
                     std::to_string(kMaxNestingDepth) + " operators and parentheses");
  }
  return false;
}

ast::ExprPtr Parser::ParseExpression() {
  const int saved = depth_;
  ast::ExprPtr expr = ParseOr();
  depth_ = saved;
  return expr;
}

namespace {

ast::ExprPtr MakeBinary(ast::BinaryOp op, ast::ExprPtr lhs, ast::ExprPtr rhs) {
  auto expr = std::make_unique<ast::Expr>();
  expr->span = Cover(lhs->span, rhs->span);
  expr->node = ast::BinaryExpr{op, std::move(lhs), std::move(rhs)};
  return expr;
}

std::optional<ast::BinaryOp> ComparisonOp(TokenKind kind) {
  switch (kind) {
    case TokenKind::kEqual: return ast::BinaryOp::kEqual;
    case TokenKind::kNotEqual: return ast::BinaryOp::kNotEqual;
    case TokenKind::kLess: return ast::BinaryOp::kLess;
    case TokenKind::kLessEqual: return ast::BinaryOp::kLessEqual;
    case TokenKind::kGreater: return ast::BinaryOp::kGreater;
    case TokenKind::kGreaterEqual: return ast::BinaryOp::kGreaterEqual;
    default: return std::nullopt;
  }
}

}  // namespace

ast::ExprPtr Parser::ParseOr() {
  ast::ExprPtr lhs = ParseAnd();
  while (!panic_ && At(TokenKind::kOrOr)) {
    if (!EnterNesting()) break;
    Advance();
    lhs = MakeBinary(ast::BinaryOp::kOr, std::move(lhs), ParseAnd());
  }
  return lhs;
}

ast::ExprPtr Parser::ParseAnd() {
  ast::ExprPtr lhs = ParseComparison();
  while (!panic_ && At(TokenKind::kAndAnd)) {
    if (!EnterNesting()) break;
    Advance();
    lhs = MakeBinary(ast::BinaryOp::kAnd, std::move(lhs), ParseComparison());
  }
  return lhs;
}

ast::ExprPtr Parser::ParseComparison() {
  ast::ExprPtr lhs = ParseAdditive();
  if (panic_) return lhs;
  if (auto op = ComparisonOp(current_.kind)) {
    if (!EnterNesting()) return lhs;
    Advance();
    lhs = MakeBinary(*op, std::move(lhs), ParseAdditive());
    if (!panic_ && ComparisonOp(current_.kind)) {
      panic_ = true;
      Diagnostic& d = sink_.Report(Code::LR003, current_.span,
                                   "expected `;` or `)`, found a second comparison `" +
                                       std::string(current_.text) + "`");
      // `a < b < c` means `a < b && b < c`: the middle operand is compared twice.
      const Span middle = std::get<ast::BinaryExpr>(lhs->node).rhs->span;
      if (middle.valid() && middle.begin < middle.end && middle.end <= file_.text().size()) {
        const std::string operand(file_.text().substr(middle.begin, middle.end - middle.begin));
        d.help = "comparisons do not chain; compare `" + operand + "` twice, joined with `&&`";
        d.fix = Fix{Span{middle.file, middle.end, middle.end}, " && " + operand,
                    "insert `&& " + operand + "`"};
      } else {
        d.help = "comparisons do not chain; combine two comparisons with `&&`";
      }
    }
  }
  return lhs;
}

ast::ExprPtr Parser::ParseAdditive() {
  ast::ExprPtr lhs = ParseMultiplicative();
  while (!panic_ && (At(TokenKind::kPlus) || At(TokenKind::kMinus))) {
    if (!EnterNesting()) break;
    const auto op = At(TokenKind::kPlus) ? ast::BinaryOp::kAdd : ast::BinaryOp::kSubtract;
    Advance();
    lhs = MakeBinary(op, std::move(lhs), ParseMultiplicative());
  }
  return lhs;
}

ast::ExprPtr Parser::ParseMultiplicative() {
  ast::ExprPtr lhs = ParseUnary();
  while (!panic_ && (At(TokenKind::kStar) || At(TokenKind::kSlash))) {
    if (!EnterNesting()) break;
    const auto op = At(TokenKind::kStar) ? ast::BinaryOp::kMultiply : ast::BinaryOp::kDivide;
    Advance();
    lhs = MakeBinary(op, std::move(lhs), ParseUnary());
  }
  return lhs;
}

ast::ExprPtr Parser::ParseUnary() {
  if (At(TokenKind::kBang) || At(TokenKind::kMinus)) {
    const Span op_span = current_.span;
    if (!EnterNesting()) return MakeError(op_span);
    const auto op = At(TokenKind::kBang) ? ast::UnaryOp::kNot : ast::UnaryOp::kNegate;
    Advance();
    ast::ExprPtr operand = ParseUnary();
    auto expr = std::make_unique<ast::Expr>();
    expr->span = Cover(op_span, operand->span);
    expr->node = ast::UnaryExpr{op, std::move(operand)};
    return expr;
  }
  return ParsePostfix();
}

ast::ExprPtr Parser::ParsePostfix() {
  ast::ExprPtr base = ParsePrimary();
  while (!panic_ && At(TokenKind::kDot)) {
    if (!EnterNesting()) break;
    Advance();
    auto member = ParseIdentifier("after `.`");
    if (!member) break;
    ast::MemberExpr access;
    access.member = std::move(*member);
    if (Accept(TokenKind::kLeftParen)) {
      access.is_call = true;
      if (!At(TokenKind::kRightParen)) {
        do {
          access.arguments.push_back(ParseExpression());
        } while (!panic_ && Accept(TokenKind::kComma));
      }
      if (!panic_) Expect(TokenKind::kRightParen, "to close the argument list");
    }
    auto expr = std::make_unique<ast::Expr>();
    expr->span = Span{id_, base->span.begin, previous_end()};
    access.base = std::move(base);
    expr->node = std::move(access);
    base = std::move(expr);
  }
  return base;
}

ast::ExprPtr Parser::ParsePrimary() {
  auto expr = std::make_unique<ast::Expr>();
  expr->span = current_.span;
  switch (current_.kind) {
    case TokenKind::kIntLiteral: {
      Token token = Advance();
      expr->node = ast::IntLiteral{token.int_value, std::string(token.text)};
      return expr;
    }
    case TokenKind::kDoubleLiteral: {
      Token token = Advance();
      expr->node = ast::DoubleLiteral{token.number, std::string(token.text)};
      return expr;
    }
    case TokenKind::kQuantityLiteral: {
      Token token = Advance();
      ast::QuantityLiteral literal;
      literal.number_spelling =
          std::string(token.text.substr(0, token.text.size() - token.unit_text.size()));
      while (!literal.number_spelling.empty() &&
             (literal.number_spelling.back() == ' ' || literal.number_spelling.back() == '\t')) {
        literal.number_spelling.pop_back();
      }
      literal.unit_spelling = std::string(token.unit_text);
      literal.unit = token.unit;
      literal.value_in_si = token.number * (token.unit != nullptr ? token.unit->to_si : 1.0);
      expr->node = std::move(literal);
      return expr;
    }
    case TokenKind::kStringLiteral: {
      ast::StringLiteral literal = ParseStringLiteral();
      expr->span = Span{id_, expr->span.begin, previous_end()};
      expr->node = std::move(literal);
      return expr;
    }
    case TokenKind::kTrue:
    case TokenKind::kFalse:
      expr->node = ast::BoolLiteral{At(TokenKind::kTrue)};
      Advance();
      return expr;
    case TokenKind::kAt: {
      Advance();
      auto name = ParseIdentifier("as the taught pose name after `@`");
      if (!name) return MakeError(expr->span);
      expr->span = Cover(expr->span, name->span);
      expr->node = ast::PoseRef{std::move(*name)};
      return expr;
    }
    case TokenKind::kIdentifier: {
      Token token = Advance();
      expr->node = ast::NameRef{ast::Identifier{std::string(token.text), token.span}};
      return expr;
    }
    case TokenKind::kLeftParen: {
      const std::uint32_t begin = current_.span.begin;
      if (!EnterNesting()) return MakeError(expr->span);
      Advance();
      ast::ExprPtr inner = ParseOr();
      if (!panic_) Expect(TokenKind::kRightParen, "to close `(`");
      inner->span = Span{id_, begin, previous_end()};
      return inner;
    }
    default:
      ErrorExpected("expression");
      return MakeError(expr->span);
  }
}

}  // namespace lr::internal
