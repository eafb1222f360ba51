// Token handling, error recovery, the file level and the pieces all model languages share.
#include "frontend/parser.h"

#include "frontend/internal/parser_impl.h"

#include <algorithm>

namespace lr {

auto Parse(const SourceFile& file, FileId id, DiagnosticSink& sink) -> ast::ModelFile {
  internal::Parser parser(file, id, sink);
  return parser.ParseFile();
}

namespace internal {
namespace {

std::string DescribeFound(const Token& token) {
  switch (token.kind) {
    case TokenKind::kEndOfFile: return "end of file";
    case TokenKind::kIdentifier: return "identifier `" + std::string(token.text) + "`";
    case TokenKind::kIntLiteral:
    case TokenKind::kDoubleLiteral:
    case TokenKind::kQuantityLiteral: return "number `" + std::string(token.text) + "`";
    case TokenKind::kStringLiteral: return "string " + std::string(token.text.substr(0, 40));
    default: {
      const std::string_view spelling = Describe(token.kind);
      const bool keyword = !spelling.empty() && std::isalpha(static_cast<unsigned char>(spelling[0]));
      return (keyword ? "keyword `" : "`") + std::string(spelling) + "`";
    }
  }
}

std::string Quote(std::string_view text) { return "`" + std::string(text) + "`"; }

}  // namespace

Parser::Parser(const SourceFile& file, FileId id, DiagnosticSink& sink)
    : file_(file), id_(id), sink_(sink), lexer_(file, id, sink) {
  current_ = lexer_.Next();
}

const Token& Parser::Peek() {
  if (!has_peeked_) {
    peeked_ = lexer_.Next();
    has_peeked_ = true;
  }
  return peeked_;
}

Token Parser::Advance() {
  Token previous = current_;
  if (previous.kind != TokenKind::kEndOfFile) previous_end_ = previous.span.end;
  if (has_peeked_) {
    current_ = peeked_;
    has_peeked_ = false;
  } else if (previous.kind != TokenKind::kEndOfFile) {
    current_ = lexer_.Next();
  }
  return previous;
}

bool Parser::Accept(TokenKind kind) {
  if (!At(kind)) return false;
  Advance();
  return true;
}

void Parser::ErrorExpected(std::string_view expected, std::string_view context,
                           bool after_previous) {
  if (panic_) return;
  panic_ = true;
  if (sink_.Saturated(id_)) return;
  std::string message = "expected " + std::string(expected);
  if (!context.empty()) message += " " + std::string(context);
  message += ", found " + DescribeFound(current_);
  // A missing terminator is best shown right after the last token when the next token is on a
  // later line (where rustc points too).
  Span span = current_.span;
  const std::string_view text = file_.text();
  if (after_previous && previous_end_ > 0 && previous_end_ <= current_.span.begin &&
      text.substr(previous_end_, current_.span.begin - previous_end_).find('\n') !=
          std::string_view::npos) {
    span = Span{id_, previous_end_, previous_end_};
  }
  sink_.Report(Code::LR003, span, std::move(message));
}

bool Parser::Expect(TokenKind kind, std::string_view context) {
  if (Accept(kind)) return true;
  // A `;` forgotten at the end of a line is reported and assumed, so the next line parses
  // normally instead of being skipped by recovery.
  const bool line_break_follows =
      previous_end_ <= current_.span.begin &&
      file_.text().substr(previous_end_, current_.span.begin - previous_end_).find('\n') !=
          std::string_view::npos;
  if (kind == TokenKind::kSemicolon && line_break_follows && !panic_) {
    if (previous_end_ == 0) {
      ErrorExpected(Quote(Describe(kind)), context, true);
      panic_ = false;
      return true;
    }
    // As ErrorExpected reports it, at the end of the line, with the `;` to insert there.
    if (!sink_.Saturated(id_)) {
      std::string message = "expected " + Quote(Describe(kind));
      if (!context.empty()) message += " " + std::string(context);
      message += ", found " + DescribeFound(current_);
      const Span end_of_line{id_, previous_end_, previous_end_};
      Diagnostic& d = sink_.Report(Code::LR003, end_of_line, std::move(message));
      d.help = "add `;` at the end of the line";
      d.fix = Fix{end_of_line, ";", "add `;`"};
    }
    return true;
  }
  ErrorExpected(Quote(Describe(kind)), context, kind == TokenKind::kSemicolon);
  return false;
}

bool Parser::ExpectWord(std::string_view word, std::string_view context) {
  if (AtWord(word)) {
    Advance();
    return true;
  }
  ErrorExpected(Quote(word), context);
  return false;
}

namespace {

// Words that start a section of a model or a model: never an item of a block inside a section,
// so meeting one there means that block's `}` is missing.
bool StartsSection(TokenKind kind) {
  switch (kind) {
    case TokenKind::kParameters:
    case TokenKind::kOutcomes:
    case TokenKind::kExecution:
    case TokenKind::kEntry:
    case TokenKind::kExit:
    case TokenKind::kDuration:
    case TokenKind::kInterface:
    case TokenKind::kPackage:
    case TokenKind::kImport:
    case TokenKind::kClassdiagram:
    case TokenKind::kAction:
    case TokenKind::kSkill:
    case TokenKind::kTask:
    case TokenKind::kProcess:
    case TokenKind::kWorkcell: return true;
    default: return false;
  }
}

}  // namespace

void Parser::Recover(std::uint32_t stop_indent, bool stop_at_sections) {
  int depth = 0;
  bool moved = false;
  while (!At(TokenKind::kEndOfFile)) {
    if (depth == 0 && moved) {
      // Inside a section block, its end shows where its `}` is missing: stop there and let the
      // block report it.
      if (stop_at_sections && StartsSection(current_.kind)) break;
      if (stop_indent != kNoIndent && FirstOnLine(current_.span.begin) &&
          IndentOfLine(current_.span.begin) <= stop_indent && !At(TokenKind::kRightBrace)) {
        break;
      }
    }
    if (At(TokenKind::kLeftBrace)) {
      ++depth;
    } else if (At(TokenKind::kRightBrace)) {
      if (depth == 0) break;
      --depth;
      if (depth == 0) {
        Advance();
        // A `{ … }` group followed by `;` (or the end of the item) ends here.
        Accept(TokenKind::kSemicolon);
        break;
      }
    } else if (At(TokenKind::kSemicolon) && depth == 0) {
      Advance();
      break;
    }
    Advance();
    moved = true;
  }
  panic_ = false;
}

std::uint32_t Parser::IndentOfLine(std::uint32_t offset) const {
  const std::string_view text = file_.text();
  std::uint32_t start = std::min<std::uint32_t>(offset, static_cast<std::uint32_t>(text.size()));
  while (start > 0 && text[start - 1] != '\n') --start;
  std::uint32_t indent = 0;
  while (start + indent < text.size() && (text[start + indent] == ' ' || text[start + indent] == '\t')) {
    ++indent;
  }
  return indent;
}

bool Parser::FirstOnLine(std::uint32_t offset) const {
  const std::string_view text = file_.text();
  for (std::uint32_t i = std::min<std::uint32_t>(offset, static_cast<std::uint32_t>(text.size()));
       i > 0; --i) {
    const char c = text[i - 1];
    if (c == '\n') return true;
    if (c != ' ' && c != '\t' && c != '\r') return false;
  }
  return true;
}

Parser::OpenBlockState Parser::OpenBlock(std::string_view what, BlockKind kind) {
  OpenBlockState block{what, kind, current_.span};
  if (panic_) {
    // After a malformed header (`skill 3 {`), skip the rest of its line to the `{`.
    while (!At(TokenKind::kLeftBrace) && !At(TokenKind::kEndOfFile) &&
           !FirstOnLine(current_.span.begin)) {
      Advance();
    }
  }
  if (At(TokenKind::kLeftBrace)) {
    block.open = Advance().span;
  } else {
    // Assumed, so that the block's items and its `}` parse as written.
    ErrorExpected("`{`", "to open " + std::string(what), true);
    block.open = Span{id_, previous_end_, previous_end_};
  }
  panic_ = false;
  block.indent = IndentOfLine(block.open.begin);
  return block;
}

bool Parser::BlockEndsWithoutBrace(OpenBlockState& block) {
  if (block.kind != BlockKind::kSection) return false;
  const bool first_on_line = FirstOnLine(current_.span.begin);
  const std::uint32_t indent = first_on_line ? IndentOfLine(current_.span.begin) : 0;
  if (block.first_item) {
    block.first_item = false;
    block.items_deeper = first_on_line && indent > block.indent;
  }
  const bool ends = StartsSection(current_.kind) ||
                    (block.items_deeper && first_on_line && indent <= block.indent);
  if (!ends) return false;
  if (!sink_.Saturated(id_)) {
    Diagnostic& d = sink_.Report(Code::LR003, Span{id_, previous_end_, previous_end_},
                                 "expected `}` to close " + std::string(block.what) + " before " +
                                     DescribeFound(current_));
    d.notes.push_back({"this `{` is never closed", block.open});
  }
  return true;
}

void Parser::CloseBlock(const OpenBlockState& block) {
  if (Accept(TokenKind::kRightBrace)) return;
  // Only the end of the file gets here; every block still open there shares one finding.
  if (unclosed_at_end_reported_ || sink_.Saturated(id_)) return;
  unclosed_at_end_reported_ = true;
  Diagnostic& d = sink_.Report(Code::LR003, Span{id_, previous_end_, previous_end_},
                               "expected `}` to close " + std::string(block.what) +
                                   ", found end of file");
  d.notes.push_back({"this `{` is never closed", block.open});
}

std::optional<ast::Identifier> Parser::ParseIdentifier(std::string_view context) {
  if (!At(TokenKind::kIdentifier)) {
    ErrorExpected("identifier", context);
    return std::nullopt;
  }
  Token token = Advance();
  return ast::Identifier{std::string(token.text), token.span};
}

std::optional<ast::QualifiedName> Parser::ParseQualifiedName(std::string_view context) {
  ast::QualifiedName name;
  auto first = ParseIdentifier(context);
  if (!first) return std::nullopt;
  // The parts are gathered in a buffer reused across names, so that a name allocates its parts
  // once, at their number (`lib.p000.Tighten00042` grew its vector three times).
  name_parts_.clear();
  name_parts_.push_back(std::move(*first));
  while (At(TokenKind::kDot) && Peek().kind == TokenKind::kIdentifier) {
    Advance();
    Token part = Advance();
    name_parts_.push_back(ast::Identifier{std::string(part.text), part.span});
  }
  name.parts.reserve(name_parts_.size());
  for (ast::Identifier& part : name_parts_) name.parts.push_back(std::move(part));
  name.span = Cover(name.parts.front().span, name.parts.back().span);
  return name;
}

std::optional<ast::TypeRef> Parser::ParseType(std::string_view context) {
  ast::TypeRef type;
  const Span span = current_.span;
  switch (current_.kind) {
    case TokenKind::kVoid: type.primitive = ast::PrimitiveType::kVoid; break;
    case TokenKind::kBoolean: type.primitive = ast::PrimitiveType::kBoolean; break;
    case TokenKind::kInt: type.primitive = ast::PrimitiveType::kInt; break;
    case TokenKind::kDouble: type.primitive = ast::PrimitiveType::kDouble; break;
    case TokenKind::kStringType: type.primitive = ast::PrimitiveType::kString; break;
    case TokenKind::kIdentifier: {
      auto name = ParseQualifiedName(context);
      if (!name) return std::nullopt;
      type.name = std::move(*name);
      type.span = type.name.span;
      return type;
    }
    default:
      ErrorExpected("type", context);
      return std::nullopt;
  }
  Advance();
  type.span = span;
  return type;
}

ast::Stereotypes Parser::ParseStereotypes() {
  ast::Stereotypes stereotypes;
  if (!At(TokenKind::kStereoOpen)) return stereotypes;
  const std::uint32_t begin = current_.span.begin;
  Advance();
  do {
    auto name = ParseIdentifier("in stereotype");
    if (!name) break;
    stereotypes.names.push_back(std::move(*name));
  } while (Accept(TokenKind::kComma));
  if (!panic_) Expect(TokenKind::kStereoClose, "to close the stereotype");
  stereotypes.span = SpanFrom(begin);
  return stereotypes;
}

ast::StringLiteral Parser::ParseStringLiteral() {
  ast::StringLiteral literal;
  if (!At(TokenKind::kStringLiteral)) {
    ErrorExpected("string");
    return literal;
  }
  Token token = Advance();
  literal.spelling = std::string(token.text);
  std::string_view body = token.text.substr(1);
  if (!body.empty() && body.back() == '"') body.remove_suffix(1);
  for (std::size_t i = 0; i < body.size(); ++i) {
    if (body[i] == '\\' && i + 1 < body.size()) {
      const char c = body[++i];
      literal.value += c == 'n' ? '\n' : c == 't' ? '\t' : c;
    } else {
      literal.value += body[i];
    }
  }
  return literal;
}

ast::ParameterBlock Parser::ParseParameterBlock() {
  ast::ParameterBlock block;
  block.present = true;
  const std::uint32_t begin = current_.span.begin;
  Advance();  // `parameters`
  ParseBlock("`parameters`", BlockKind::kSection, [&]() {
    const std::uint32_t item_begin = current_.span.begin;
    ast::ParameterDecl decl;
    auto type = ParseType("for a parameter");
    if (!type) return false;
    decl.type = std::move(*type);
    auto name = ParseIdentifier("as the parameter name");
    if (!name) return false;
    decl.name = std::move(*name);
    if (Accept(TokenKind::kAssign)) {
      decl.default_value = ParseExpression();
      if (panic_) return false;
    }
    if (!Expect(TokenKind::kSemicolon, "after the parameter")) return false;
    decl.span = SpanFrom(item_begin);
    block.parameters.push_back(std::move(decl));
    return true;
  });
  block.span = SpanFrom(begin);
  return block;
}

void Parser::ParseImports(ast::ModelFile& file) {
  while (At(TokenKind::kImport)) {
    const std::uint32_t begin = current_.span.begin;
    Advance();
    ast::Import import;
    auto name = ParseQualifiedName("after `import`");
    if (name) {
      import.name = std::move(*name);
      if (At(TokenKind::kDot) && Peek().kind == TokenKind::kStar) {
        Advance();
        Advance();
        import.wildcard = true;
      }
      if (Expect(TokenKind::kSemicolon, "after the import")) {
        import.span = SpanFrom(begin);
        file.imports.push_back(std::move(import));
        continue;
      }
    }
    Recover();
  }
}

ast::ModelFile Parser::ParseFile() {
  ast::ModelFile result;
  result.file = id_;
  if (At(TokenKind::kPackage)) {
    const std::uint32_t begin = current_.span.begin;
    Advance();
    auto name = ParseQualifiedName("after `package`");
    if (name && Expect(TokenKind::kSemicolon, "after the package name")) {
      result.package = std::move(*name);
      result.package_span = SpanFrom(begin);
    } else {
      Recover();
    }
  }
  ParseImports(result);
  if (At(TokenKind::kPackage)) {
    ErrorExpected("a model", "(`package` must come first, before the imports)");
    Recover();
    ParseImports(result);
  }

  const std::uint32_t begin = current_.span.begin;
  ast::Stereotypes stereotypes = ParseStereotypes();
  if (panic_) Recover();
  switch (current_.kind) {
    case TokenKind::kClassdiagram:
      result.model = ParseClassDiagram(std::move(stereotypes), begin);
      break;
    case TokenKind::kAction: result.model = ParseAction(); break;
    case TokenKind::kSkill:
    case TokenKind::kTask:
    case TokenKind::kProcess: result.model = ParseNet(); break;
    case TokenKind::kWorkcell: result.model = ParseWorkcell(); break;
    default:
      ErrorExpected(
          "a model (`classdiagram`, `action`, `skill`, `task`, `process` or `workcell`)");
      break;
  }
  if (!At(TokenKind::kEndOfFile)) {
    panic_ = false;
    ErrorExpected("end of file", "(a file holds one model)");
    while (!At(TokenKind::kEndOfFile)) Advance();
  }
  result.comments = lexer_.comments();
  return result;
}

}  // namespace internal
}  // namespace lr
