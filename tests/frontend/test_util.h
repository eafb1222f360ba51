#pragma once
// Helpers shared by the frontend tests.

#include <string>
#include <vector>

#include "frontend/ast.h"
#include "frontend/diagnostic.h"
#include "frontend/lexer.h"
#include "frontend/parser.h"

namespace lr::testing_util {

struct Parsed {
  SourceManager sources;
  ast::ModelFile file;
  std::vector<Diagnostic> diagnostics;
  std::vector<std::string> codes;  // "LR003@3:5" in source order
};

inline std::unique_ptr<Parsed> ParseText(const std::string& text) {
  auto parsed = std::make_unique<Parsed>();
  const FileId id = parsed->sources.Add("test.skill", text);
  DiagnosticSink sink;
  parsed->file = Parse(parsed->sources.file(id), id, sink);
  parsed->diagnostics = sink.Take();
  SortDiagnostics(parsed->diagnostics, parsed->sources);
  for (const Diagnostic& d : parsed->diagnostics) {
    const LineCol at = parsed->sources.file(id).Locate(d.span.begin);
    parsed->codes.push_back(std::string(Info(d.code).name) + "@" + std::to_string(at.line) + ":" +
                            std::to_string(at.column));
  }
  return parsed;
}

inline std::vector<Token> LexAll(const std::string& text, std::vector<Diagnostic>* out = nullptr) {
  static SourceManager sources;  // tokens point into it
  const FileId id = sources.Add("lex.skill", text);
  DiagnosticSink sink;
  Lexer lexer(sources.file(id), id, sink);
  std::vector<Token> tokens;
  for (Token t = lexer.Next(); t.kind != TokenKind::kEndOfFile; t = lexer.Next()) {
    tokens.push_back(t);
  }
  if (out) *out = sink.Take();
  return tokens;
}

}  // namespace lr::testing_util
