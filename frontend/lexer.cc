#include "frontend/lexer.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <limits>

namespace lr {
namespace {

bool IsIdentStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool IsIdentChar(char c) { return IsIdentStart(c) || (c >= '0' && c <= '9'); }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// Length of the UTF-8 sequence at `text[i]`, or 0 if the bytes there are not valid UTF-8.
std::size_t Utf8SequenceLength(std::string_view text, std::size_t i) {
  const auto c = static_cast<unsigned char>(text[i]);
  if (c < 0x80) return 1;
  std::size_t len = 0;
  if (c >= 0xC2 && c <= 0xDF) len = 2;
  else if (c >= 0xE0 && c <= 0xEF) len = 3;
  else if (c >= 0xF0 && c <= 0xF4) len = 4;
  else return 0;
  if (i + len > text.size()) return 0;
  for (std::size_t k = 1; k < len; ++k) {
    if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return 0;
  }
  const auto c1 = static_cast<unsigned char>(text[i + 1]);
  if (c == 0xE0 && c1 < 0xA0) return 0;  // overlong
  if (c == 0xED && c1 >= 0xA0) return 0;  // surrogates
  if (c == 0xF0 && c1 < 0x90) return 0;  // overlong
  if (c == 0xF4 && c1 >= 0x90) return 0;  // above U+10FFFF
  return len;
}

std::string Hex(unsigned value) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%02X", value);
  return buffer;
}

}  // namespace

bool IsValidUtf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t len = Utf8SequenceLength(text, i);
    if (len == 0) return false;
    i += len;
  }
  return true;
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  // Optimal string alignment: insertions, deletions, substitutions, and two swapped neighbours
  // as one edit (the commonest typo: `doen` for `done`). Three rows.
  std::vector<std::size_t> before(b.size() + 1), previous(b.size() + 1), row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      row[j] = std::min({previous[j] + 1, row[j - 1] + 1,
                         previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        row[j] = std::min(row[j], before[j - 2] + 1);
      }
    }
    std::swap(before, previous);
    std::swap(previous, row);
  }
  return previous[b.size()];
}

Lexer::Lexer(const SourceFile& file, FileId id, DiagnosticSink& sink)
    : text_(file.text()), id_(id), sink_(sink) {
  // A byte-order mark is not part of the model.
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
}

char Lexer::Peek(std::size_t ahead) const {
  return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
}

Token Lexer::Make(TokenKind kind, std::uint32_t begin) {
  Token token;
  token.kind = kind;
  token.span = Span{id_, begin, pos_};
  token.text = text_.substr(begin, pos_ - begin);
  return token;
}

void Lexer::SkipTriviaAndComments() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
      ++pos_;
      continue;
    }
    if (c == '/' && (Peek(1) == '/' || Peek(1) == '*')) {
      const std::uint32_t begin = pos_;
      bool own_line = true;
      for (std::uint32_t k = begin; k > 0 && text_[k - 1] != '\n'; --k) {
        if (text_[k - 1] != ' ' && text_[k - 1] != '\t') {
          own_line = false;
          break;
        }
      }
      if (Peek(1) == '/') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
        std::uint32_t end = pos_;
        if (end > begin && text_[end - 1] == '\r') --end;
        comments_.push_back(Comment{Span{id_, begin, end}, text_.substr(begin, end - begin),
                                    own_line});
      } else {
        const std::size_t close = text_.find("*/", pos_ + 2);
        if (close == std::string_view::npos) {
          pos_ = static_cast<std::uint32_t>(text_.size());
          sink_.Report(Code::LR002, Span{id_, begin, begin + 2},
                       "block comment is never closed; `/*` needs a matching `*/`");
          continue;
        }
        pos_ = static_cast<std::uint32_t>(close + 2);
        comments_.push_back(Comment{Span{id_, begin, pos_}, text_.substr(begin, pos_ - begin),
                                    own_line});
      }
      const Comment& comment = comments_.back();
      if (!IsValidUtf8(comment.text)) {
        sink_.Report(Code::LR001, comment.span, "comment is not valid UTF-8");
      }
      continue;
    }
    return;
  }
}

void Lexer::ReportInvalidBytes() {
  // One finding for a whole run of bytes that cannot start a token, so binary input gives a
  // handful of findings instead of one per byte.
  const std::uint32_t begin = pos_;
  std::string first;
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x80 && (IsIdentChar(c) || c == ' ' || c == '\n' || c == '\t' || c == '\r' ||
                     c == '"' || c == ';' || c == '{' || c == '}' || c == '(' || c == ')' ||
                     c == '/')) {
      break;
    }
    const std::size_t len = Utf8SequenceLength(text_, pos_);
    if (first.empty()) {
      if (len == 0) {
        first = "byte 0x" + Hex(u) + ", which is not valid UTF-8";
      } else if (len == 1) {
        first = u < 0x20 || u == 0x7F ? "control character 0x" + Hex(u)
                                      : "character `" + std::string(1, c) + "`";
      } else {
        first = "character `" + std::string(text_.substr(pos_, len)) + "`";
      }
    }
    pos_ += static_cast<std::uint32_t>(len == 0 ? 1 : len);
  }
  std::string message = "unexpected " + first;
  if (pos_ - begin > 1 && first.find("character `") != 0) message += " (and what follows it)";
  sink_.Report(Code::LR001, Span{id_, begin, pos_}, message);
}

Token Lexer::Next() {
  for (;;) {
    SkipTriviaAndComments();
    if (pos_ >= text_.size()) {
      const auto end = static_cast<std::uint32_t>(text_.size());
      return Token{TokenKind::kEndOfFile, Span{id_, end, end}, {}, 0, 0, {}, nullptr, {}};
    }
    const char c = text_[pos_];
    if (IsDigit(c)) return LexNumber();
    if (IsIdentStart(c)) return LexWord();
    if (c == '"') return LexString();
    if (Token token = LexPunctuation(); token.kind != TokenKind::kEndOfFile) return token;
    ReportInvalidBytes();
  }
}

Token Lexer::LexWord() {
  const std::uint32_t begin = pos_;
  while (pos_ < text_.size() && IsIdentChar(text_[pos_])) ++pos_;
  Token token = Make(TokenKind::kIdentifier, begin);
  token.kind = KeywordKind(token.text);
  return token;
}

Token Lexer::LexNumber() {
  const std::uint32_t begin = pos_;
  while (IsDigit(Peek())) ++pos_;
  bool is_double = false;
  if (Peek() == '.' && IsDigit(Peek(1))) {
    is_double = true;
    ++pos_;
    while (IsDigit(Peek())) ++pos_;
  }
  if ((Peek() == 'e' || Peek() == 'E') &&
      (IsDigit(Peek(1)) || ((Peek(1) == '+' || Peek(1) == '-') && IsDigit(Peek(2))))) {
    is_double = true;
    pos_ += 2;
    while (IsDigit(Peek())) ++pos_;
  }
  // A digit run glued to letters (`12abc`) that is not a unit is malformed.
  Token token = Make(is_double ? TokenKind::kDoubleLiteral : TokenKind::kIntLiteral, begin);
  token.number_text = token.text;
  if (is_double) {
    const auto [ptr, ec] =
        std::from_chars(token.text.data(), token.text.data() + token.text.size(), token.number);
    if (ec != std::errc() || ptr != token.text.data() + token.text.size()) {
      sink_.Report(Code::LR001, token.span,
                   "number `" + std::string(token.text) + "` is out of range for a double");
      token.number = 0;
    }
  } else {
    const auto [ptr, ec] = std::from_chars(token.text.data(),
                                           token.text.data() + token.text.size(), token.int_value);
    if (ec != std::errc()) {
      sink_.Report(Code::LR001, token.span,
                   "integer `" + std::string(token.text) + "` does not fit in 64 bits");
      token.int_value = 0;
    }
    token.number = static_cast<double>(token.int_value);
  }
  ReadUnit(token);
  return token;
}

void Lexer::ReadUnit(Token& token) {
  // Optional blanks (not line breaks), then a unit written without inner spaces.
  std::uint32_t cursor = pos_;
  while (cursor < text_.size() && (text_[cursor] == ' ' || text_[cursor] == '\t')) ++cursor;
  if (cursor >= text_.size() || !IsIdentStart(text_[cursor])) return;
  const bool glued = cursor == pos_;
  auto read_word = [&](std::uint32_t from) {
    std::uint32_t end = from;
    while (end < text_.size() && IsIdentChar(text_[end])) ++end;
    return end;
  };
  const std::uint32_t word_end = read_word(cursor);
  const std::string_view word = text_.substr(cursor, word_end - cursor);
  // Keywords follow numbers legitimately (`length 0.3 at (…)` is LR3xx, not an unknown unit).
  if (!glued && (KeywordKind(word) != TokenKind::kIdentifier || IsWorkcellKeyword(word))) return;
  std::uint32_t unit_end = word_end;
  if (word_end + 1 < text_.size() && text_[word_end] == '/' && IsIdentStart(text_[word_end + 1])) {
    const std::uint32_t compound_end = read_word(word_end + 1);
    // `mm/s`, or a compound in a common spelling (`mm/sec`: one unknown unit with a
    // suggestion) rather than a unit divided by a name (`5 mm/t` stays a division).
    const std::string_view compound = text_.substr(cursor, compound_end - cursor);
    if (FindUnit(compound) != nullptr || !FindUnit(word) ||
        SuggestUnit(compound, false) != nullptr) {
      unit_end = compound_end;
    }
  }
  const std::string_view spelling = text_.substr(cursor, unit_end - cursor);
  token.kind = TokenKind::kQuantityLiteral;
  token.unit_text = spelling;
  token.unit = FindUnit(spelling);
  pos_ = unit_end;
  token.span.end = pos_;
  token.text = text_.substr(token.span.begin, pos_ - token.span.begin);
  if (token.unit == nullptr) {
    Diagnostic& d = sink_.Report(Code::LR004, Span{id_, cursor, unit_end},
                                 "unknown unit `" + std::string(spelling) + "`");
    if (const Unit* best = SuggestUnit(spelling)) {
      d.help = "did you mean `" + std::string(best->spelling) + "`?";
      d.fix =
          Fix{Span{id_, cursor, unit_end}, std::string(best->spelling),
              "replace `" + std::string(spelling) + "` with `" + std::string(best->spelling) + "`"};
    } else {
      std::string list;
      for (const Unit& unit : AllUnits()) {
        if (!list.empty()) list += ", ";
        list += "`" + std::string(unit.spelling) + "`";
      }
      d.notes.push_back({"the units are " + list, Span{}});
    }
  }
}

Token Lexer::LexString() {
  const std::uint32_t begin = pos_;
  ++pos_;
  while (pos_ < text_.size() && text_[pos_] != '"' && text_[pos_] != '\n') {
    if (text_[pos_] == '\\' && pos_ + 1 < text_.size()) {
      const char escaped = text_[pos_ + 1];
      if (escaped != '"' && escaped != '\\' && escaped != 'n' && escaped != 't') {
        sink_.Report(Code::LR001, Span{id_, pos_, pos_ + 2},
                     "unknown escape `\\" + std::string(1, escaped) +
                         "` in string; the escapes are `\\\"`, `\\\\`, `\\n` and `\\t`");
      }
      pos_ += 2;
      continue;
    }
    ++pos_;
  }
  if (pos_ >= text_.size() || text_[pos_] != '"') {
    sink_.Report(Code::LR002, Span{id_, begin, begin + 1},
                 "string is never closed; a `\"` must end it on the same line");
    Token token = Make(TokenKind::kStringLiteral, begin);
    return token;
  }
  ++pos_;
  Token token = Make(TokenKind::kStringLiteral, begin);
  if (!IsValidUtf8(token.text)) {
    sink_.Report(Code::LR001, token.span, "string is not valid UTF-8");
  }
  return token;
}

Token Lexer::LexPunctuation() {
  const std::uint32_t begin = pos_;
  const char c = Peek();
  const char n = Peek(1);
  auto two = [&](TokenKind kind) {
    pos_ += 2;
    return Make(kind, begin);
  };
  auto one = [&](TokenKind kind) {
    pos_ += 1;
    return Make(kind, begin);
  };
  switch (c) {
    case '{': return one(TokenKind::kLeftBrace);
    case '}': return one(TokenKind::kRightBrace);
    case '(': return one(TokenKind::kLeftParen);
    case ')': return one(TokenKind::kRightParen);
    case ';': return one(TokenKind::kSemicolon);
    case ',': return one(TokenKind::kComma);
    case '.': return one(TokenKind::kDot);
    case ':': return one(TokenKind::kColon);
    case '@': return one(TokenKind::kAt);
    case '+': return one(TokenKind::kPlus);
    case '*': return one(TokenKind::kStar);
    case '/': return one(TokenKind::kSlash);
    case '-': return n == '>' ? two(TokenKind::kArrow) : one(TokenKind::kMinus);
    case '=': return n == '=' ? two(TokenKind::kEqual) : one(TokenKind::kAssign);
    case '!': return n == '=' ? two(TokenKind::kNotEqual) : one(TokenKind::kBang);
    case '<':
      if (n == '=') return two(TokenKind::kLessEqual);
      if (n == '<') return two(TokenKind::kStereoOpen);
      return one(TokenKind::kLess);
    case '>':
      if (n == '=') return two(TokenKind::kGreaterEqual);
      if (n == '>') return two(TokenKind::kStereoClose);
      return one(TokenKind::kGreater);
    case '&':
    case '|':
      if (n == c) return two(c == '&' ? TokenKind::kAndAnd : TokenKind::kOrOr);
      {
        pos_ += 1;
        Diagnostic& d = sink_.Report(Code::LR001, Span{id_, begin, pos_},
                                     "unexpected character `" + std::string(1, c) + "`");
        d.help = std::string("the logical operator is written `") + c + c + "`";
        d.fix =
            Fix{Span{id_, begin, pos_}, std::string(2, c), std::string("write `") + c + c + "`"};
        return Make(c == '&' ? TokenKind::kAndAnd : TokenKind::kOrOr, begin);
      }
    default: break;
  }
  Token none;
  none.kind = TokenKind::kEndOfFile;
  return none;
}

}  // namespace lr
