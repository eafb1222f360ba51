#pragma once
// The recursive-descent parser shared by the parse_*.cc files. Not for use outside frontend/.

#include <initializer_list>
#include <string>

#include "frontend/ast.h"
#include "frontend/diagnostic.h"
#include "frontend/lexer.h"
#include "frontend/parser.h"

namespace lr::internal {

class Parser {
 public:
  Parser(const SourceFile& file, FileId id, DiagnosticSink& sink);
  ast::ModelFile ParseFile();

 private:
  // Token stream.
  const Token& current() const { return current_; }
  const Token& lookahead() { return Peek(); }
  const Token& Peek();
  bool At(TokenKind kind) const { return current_.kind == kind; }
  bool AtWord(std::string_view word) const {
    return current_.kind == TokenKind::kIdentifier && current_.text == word;
  }
  Token Advance();
  bool Accept(TokenKind kind);
  /// Consumes `kind` or reports LR003 "expected `what`, found …" and returns false.
  bool Expect(TokenKind kind, std::string_view context = {});
  bool ExpectWord(std::string_view word, std::string_view context = {});
  /// `after_previous`: a missing terminator, shown right after the previous token when the
  /// current one is on a later line.
  void ErrorExpected(std::string_view expected, std::string_view context = {},
                     bool after_previous = false);
  /// Skips to just after the next `;` or to the `}` that closes the current block (not
  /// consumed), stepping over nested braces. Ends panic mode.
  void Recover();
  std::uint32_t previous_end() const { return previous_end_; }
  Span SpanFrom(std::uint32_t begin) const { return Span{id_, begin, previous_end_}; }

  // Shared pieces (parser.cc).
  std::optional<ast::Identifier> ParseIdentifier(std::string_view context = {});
  std::optional<ast::QualifiedName> ParseQualifiedName(std::string_view context = {});
  std::optional<ast::TypeRef> ParseType(std::string_view context = {});
  ast::Stereotypes ParseStereotypes();
  ast::ParameterBlock ParseParameterBlock();
  ast::StringLiteral ParseStringLiteral();
  void ParseImports(ast::ModelFile& file);

  // Expressions (parse_expression.cc).
  ast::ExprPtr ParseExpression();
  ast::ExprPtr ParseOr();
  ast::ExprPtr ParseAnd();
  ast::ExprPtr ParseComparison();
  ast::ExprPtr ParseAdditive();
  ast::ExprPtr ParseMultiplicative();
  ast::ExprPtr ParseUnary();
  ast::ExprPtr ParsePostfix();
  ast::ExprPtr ParsePrimary();
  ast::ExprPtr MakeError(Span span);
  bool EnterNesting();

  // Models (parse_class_diagram.cc, parse_action.cc, parse_net.cc, parse_workcell.cc).
  ast::ClassDiagram ParseClassDiagram(ast::Stereotypes stereotypes, std::uint32_t begin);
  std::optional<ast::Interface> ParseInterface();
  std::optional<ast::Method> ParseMethod();
  ast::Action ParseAction();
  ast::Net ParseNet();
  bool ParseNetNode(ast::Net& net);
  bool ParseTransition(ast::Net& net);
  ast::Workcell ParseWorkcell();
  bool ParseWorkcellItem(ast::Workcell& cell);
  std::optional<ast::Vec3> ParseVec3(std::string_view context);
  std::optional<ast::ShapeItem> ParseShape(bool movable);
  std::optional<ast::Placement> ParsePlacement(std::string_view context);
  /// A URDF link or body name: an identifier or a string literal.
  std::optional<ast::LinkName> ParseLinkName(std::string_view context);
  /// `( Expr { , Expr } )` into `values`; false after a syntax error.
  bool ParseTuple(std::string_view context, std::vector<ast::ExprPtr>& values, Span& span);

  /// Parses `{ item* }` calling `item` until `}`; recovers after each failed item.
  template <typename ItemFn>
  void ParseBlockItems(ItemFn&& item);

  const SourceFile& file_;
  FileId id_;
  DiagnosticSink& sink_;
  Lexer lexer_;
  Token current_;
  Token peeked_;
  bool has_peeked_ = false;
  std::uint32_t previous_end_ = 0;
  bool panic_ = false;  // an error was reported and not yet recovered from
  int depth_ = 0;
  bool too_deep_reported_ = false;
};

template <typename ItemFn>
void Parser::ParseBlockItems(ItemFn&& item) {
  while (!At(TokenKind::kRightBrace) && !At(TokenKind::kEndOfFile)) {
    const std::uint32_t before = current_.span.begin;
    const bool before_was_eof = At(TokenKind::kEndOfFile);
    if (!item() || panic_) {
      Recover();
      // Always make progress, whatever the item did.
      if (current_.span.begin == before && !before_was_eof && !At(TokenKind::kRightBrace)) {
        Advance();
      }
    }
  }
}

}  // namespace lr::internal
