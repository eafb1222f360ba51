// Class diagrams (docs/language.md, Class diagrams).
#include "frontend/internal/parser_impl.h"

namespace lr::internal {

ast::ClassDiagram Parser::ParseClassDiagram(ast::Stereotypes stereotypes, std::uint32_t begin) {
  ast::ClassDiagram diagram;
  diagram.stereotypes = std::move(stereotypes);
  Advance();  // `classdiagram`
  if (auto name = ParseIdentifier("as the class diagram name")) diagram.name = std::move(*name);
  ParseBlock("class diagram `" + diagram.name.name + "`", BlockKind::kModel, [&]() {
    auto interface = ParseInterface();
    if (!interface) return false;
    diagram.interfaces.push_back(std::move(*interface));
    return true;
  });
  diagram.span = SpanFrom(begin);
  return diagram;
}

std::optional<ast::Interface> Parser::ParseInterface() {
  const std::uint32_t begin = current_.span.begin;
  ast::Interface interface;
  interface.stereotypes = ParseStereotypes();
  if (panic_) return std::nullopt;
  if (!Expect(TokenKind::kInterface)) return std::nullopt;
  auto name = ParseIdentifier("as the interface name");
  if (!name) return std::nullopt;
  interface.name = std::move(*name);
  if (Accept(TokenKind::kExtends)) {
    do {
      auto base = ParseQualifiedName("after `extends`");
      if (!base) return std::nullopt;
      interface.extends.push_back(std::move(*base));
    } while (Accept(TokenKind::kComma));
  }
  if (Accept(TokenKind::kSemicolon)) {
    interface.span = SpanFrom(begin);
    return interface;
  }
  if (!At(TokenKind::kLeftBrace) && !FirstOnLine(current_.span.begin)) {
    ErrorExpected("`{` or `;`", "after the interface");
    return std::nullopt;
  }
  interface.has_body = true;
  ParseBlock("interface `" + interface.name.name + "`", BlockKind::kSection, [&]() {
    auto method = ParseMethod();
    if (!method) return false;
    interface.methods.push_back(std::move(*method));
    return true;
  });
  interface.span = SpanFrom(begin);
  return interface;
}

std::optional<ast::Method> Parser::ParseMethod() {
  const std::uint32_t begin = current_.span.begin;
  ast::Method method;
  method.stereotypes = ParseStereotypes();
  if (panic_) return std::nullopt;
  auto return_type = ParseType("as the method's return type");
  if (!return_type) return std::nullopt;
  method.return_type = std::move(*return_type);
  auto name = ParseIdentifier("as the method name");
  if (!name) return std::nullopt;
  method.name = std::move(*name);
  if (!Expect(TokenKind::kLeftParen, "after the method name")) return std::nullopt;
  if (!At(TokenKind::kRightParen)) {
    do {
      ast::MethodParam param;
      auto type = ParseType("for a method parameter");
      if (!type) return std::nullopt;
      param.type = std::move(*type);
      auto param_name = ParseIdentifier("as the parameter name");
      if (!param_name) return std::nullopt;
      param.name = std::move(*param_name);
      method.params.push_back(std::move(param));
    } while (Accept(TokenKind::kComma));
  }
  if (!Expect(TokenKind::kRightParen, "to close the parameter list")) return std::nullopt;
  if (!Expect(TokenKind::kSemicolon, "after the method")) return std::nullopt;
  method.span = SpanFrom(begin);
  return method;
}

}  // namespace lr::internal
