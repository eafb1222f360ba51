#pragma once
/// Lexer: bytes of one file to tokens, on demand (a 50 MB file never becomes a token vector).
/// Reports LR001 (unexpected character, malformed literal, invalid UTF-8), LR002 (unterminated
/// comment or string) and LR004 (unknown unit). Comments are collected for the pretty printer.

#include <string>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/source.h"
#include "frontend/token.h"

namespace lr {

struct Comment {
  Span span;
  std::string_view text;  // including `//` or `/* */`
  bool own_line = false;  // nothing but white space precedes it on its line
};

class Lexer {
 public:
  Lexer(const SourceFile& file, FileId id, DiagnosticSink& sink);

  /// The next token; after the end, kEndOfFile forever.
  Token Next();
  const std::vector<Comment>& comments() const { return comments_; }

 private:
  void SkipTriviaAndComments();
  Token LexNumber();
  Token LexString();
  Token LexWord();
  Token LexPunctuation();
  void ReadUnit(Token& token);
  void ReportInvalidBytes();
  Token Make(TokenKind kind, std::uint32_t begin);
  char Peek(std::size_t ahead = 0) const;

  std::string_view text_;
  FileId id_;
  DiagnosticSink& sink_;
  std::uint32_t pos_ = 0;
  std::vector<Comment> comments_;
};

/// True if `text` is valid UTF-8.
bool IsValidUtf8(std::string_view text);
/// Edit distance (insertions, deletions, substitutions, swapped neighbours), for "did you mean".
std::size_t EditDistance(std::string_view a, std::string_view b);

}  // namespace lr
