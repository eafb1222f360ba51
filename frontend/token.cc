#include "frontend/token.h"

#include <array>

namespace lr {

std::string_view Describe(TokenKind kind) {
  switch (kind) {
    case TokenKind::kEndOfFile: return "end of file";
    case TokenKind::kIdentifier: return "identifier";
    case TokenKind::kIntLiteral: return "integer";
    case TokenKind::kDoubleLiteral: return "number";
    case TokenKind::kQuantityLiteral: return "quantity";
    case TokenKind::kStringLiteral: return "string";
#define LR_TOKEN_KIND(kind, spelling) \
  case TokenKind::kind: return spelling;
      LR_KEYWORDS(LR_TOKEN_KIND) LR_PUNCTUATION(LR_TOKEN_KIND)
#undef LR_TOKEN_KIND
  }
  return "token";
}

TokenKind KeywordKind(std::string_view text) {
#define LR_TOKEN_KIND(kind, spelling) \
  if (text == spelling) return TokenKind::kind;
  LR_KEYWORDS(LR_TOKEN_KIND)
#undef LR_TOKEN_KIND
  return TokenKind::kIdentifier;
}

bool IsWorkcellKeyword(std::string_view text) {
  static constexpr std::array<std::string_view, 29> kWords = {
      "robot", "urdf", "srdf", "tip", "base", "rpy", "tool", "mount", "tcp", "open", "suction",
      "box", "cylinder", "sphere", "mesh", "file", "scale", "size", "radius", "length", "at",
      "object", "contact", "allow", "with", "pose", "joints", "near", "bind"};
  for (std::string_view word : kWords) {
    if (word == text) return true;
  }
  return false;
}

}  // namespace lr
