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
  /// consumed), stepping over nested braces. Inside a section block it also stops before a
  /// section keyword (`stop_at_sections`) or a line indented no deeper than `stop_indent`,
  /// where the block's `}` is evidently missing. Ends panic mode.
  static constexpr std::uint32_t kNoIndent = 0xffffffffu;
  void Recover(std::uint32_t stop_indent = kNoIndent, bool stop_at_sections = false);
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

  /// What may end a block whose `}` is missing.
  enum class BlockKind {
    kModel,    // a model's body: only the end of the file
    kSection,  // a block inside a model (`parameters`, `execution`, an interface): also a
               // section keyword that cannot start an item of it, or a line indented no deeper
               // than the line that opened it (when its items are indented deeper)
  };
  struct OpenBlockState {
    std::string_view what;
    BlockKind kind;
    Span open;                 // the `{`, or where it was assumed
    std::uint32_t indent = 0;  // of the line that opened the block
    bool first_item = true;
    bool items_deeper = false;  // the first item starts a line indented deeper than `indent`
  };
  /// Parses `{ item* }` of `what` ("the net", "`parameters`"), calling `item` for each item and
  /// recovering after each failed one. A missing `{` is reported and assumed; a missing `}` is
  /// reported where the block evidently ended and assumed there, so that the rest of the file
  /// parses as intended (one mistake, one finding).
  template <typename ItemFn>
  void ParseBlock(std::string_view what, BlockKind kind, ItemFn&& item);
  /// The `{` of a block: consumed, or reported and assumed.
  OpenBlockState OpenBlock(std::string_view what, BlockKind kind);
  /// True (after reporting) when the `}` of `block` is evidently missing before the current
  /// token.
  bool BlockEndsWithoutBrace(OpenBlockState& block);
  /// The closing `}` of a block: consumed, or reported (at the end of the file, once).
  void CloseBlock(const OpenBlockState& block);
  /// Leading white space of the line holding `offset`, and whether `offset` starts its line.
  std::uint32_t IndentOfLine(std::uint32_t offset) const;
  bool FirstOnLine(std::uint32_t offset) const;


  const SourceFile& file_;
  FileId id_;
  DiagnosticSink& sink_;
  Lexer lexer_;
  Token current_;
  Token peeked_;
  bool has_peeked_ = false;
  std::uint32_t previous_end_ = 0;
  bool panic_ = false;  // an error was reported and not yet recovered from
  bool unclosed_at_end_reported_ = false;  // one "found end of file" for all open blocks
  int depth_ = 0;
  bool too_deep_reported_ = false;
  // The assignments of the transition being parsed, reused from one transition to the next so
  // that each transition allocates its assignments once, at their number.
  std::vector<ast::Assignment> assignments_;
  // The parts of the qualified name being parsed, reused likewise.
  std::vector<ast::Identifier> name_parts_;
};

template <typename ItemFn>
void Parser::ParseBlock(std::string_view what, BlockKind kind, ItemFn&& item) {
  OpenBlockState block = OpenBlock(what, kind);
  while (!At(TokenKind::kRightBrace) && !At(TokenKind::kEndOfFile)) {
    if (BlockEndsWithoutBrace(block)) return;
    const std::uint32_t before = current_.span.begin;
    if (!item() || panic_) {
      Recover(block.kind == BlockKind::kSection && block.items_deeper ? block.indent : kNoIndent,
              block.kind == BlockKind::kSection);
      // Always make progress, whatever the item did.
      if (current_.span.begin == before && !At(TokenKind::kEndOfFile) &&
          !At(TokenKind::kRightBrace)) {
        Advance();
      }
    }
  }
  CloseBlock(block);
}

}  // namespace lr::internal
