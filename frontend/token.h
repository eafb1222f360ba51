#pragma once
/// Tokens of the LightRocks languages (docs/language.md, Lexical structure).

#include <cstdint>
#include <string_view>

#include "frontend/source.h"
#include "frontend/units.h"

namespace lr {

// X(kind, spelling)
#define LR_KEYWORDS(X)                                                                       \
  X(kPackage, "package") X(kImport, "import") X(kClassdiagram, "classdiagram")               \
  X(kInterface, "interface") X(kExtends, "extends") X(kVoid, "void") X(kBoolean, "boolean")  \
  X(kInt, "int") X(kDouble, "double") X(kStringType, "String") X(kAction, "action")          \
  X(kParameters, "parameters") X(kExecution, "execution") X(kEntry, "entry")                 \
  X(kExit, "exit") X(kSkill, "skill") X(kTask, "task") X(kProcess, "process")                \
  X(kOutcomes, "outcomes") X(kStart, "start") X(kDuration, "duration")                       \
  X(kWorkcell, "workcell") X(kTrue, "true") X(kFalse, "false")

#define LR_PUNCTUATION(X)                                                                  \
  X(kLeftBrace, "{") X(kRightBrace, "}") X(kLeftParen, "(") X(kRightParen, ")")            \
  X(kSemicolon, ";") X(kComma, ",") X(kDot, ".") X(kColon, ":") X(kArrow, "->")            \
  X(kAt, "@") X(kAssign, "=") X(kEqual, "==") X(kNotEqual, "!=") X(kLess, "<")             \
  X(kLessEqual, "<=") X(kGreater, ">") X(kGreaterEqual, ">=") X(kPlus, "+") X(kMinus, "-") \
  X(kStar, "*") X(kSlash, "/") X(kBang, "!") X(kAndAnd, "&&") X(kOrOr, "||")              \
  X(kStereoOpen, "<<") X(kStereoClose, ">>")

enum class TokenKind : std::uint8_t {
  kEndOfFile,
  kIdentifier,
  kIntLiteral,
  kDoubleLiteral,
  kQuantityLiteral,  // a number with a unit: `90 deg`
  kStringLiteral,
#define LR_TOKEN_KIND(kind, spelling) kind,
  LR_KEYWORDS(LR_TOKEN_KIND) LR_PUNCTUATION(LR_TOKEN_KIND)
#undef LR_TOKEN_KIND
};

/// How the kind is written in source, or a description ("identifier") for classes of tokens.
std::string_view Describe(TokenKind kind);
/// The keyword with this spelling, or kIdentifier.
TokenKind KeywordKind(std::string_view text);
/// True for the words reserved inside a workcell (docs/language.md, Workcells).
bool IsWorkcellKeyword(std::string_view text);

struct Token {
  TokenKind kind = TokenKind::kEndOfFile;
  Span span;
  std::string_view text;  // the token as written (for literals the whole literal)
  // Literal payloads.
  std::int64_t int_value = 0;
  double number = 0;             // the number as written, before unit conversion
  std::string_view number_text;  // digits of a quantity literal
  const Unit* unit = nullptr;    // quantity literal; nullptr after LR004
  std::string_view unit_text;
};

}  // namespace lr
