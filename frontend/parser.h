#pragma once
/// Parser: one file's text to its syntax tree (docs/language.md). Recovers from syntax errors
/// by skipping to the next `;` or the closing `}` and reports every error of the file (LR003),
/// plus the lexer's LR001/LR002/LR004. Expression nesting deeper than `kMaxNestingDepth` is a
/// clean LR003, never a stack overflow.

#include "frontend/ast.h"
#include "frontend/diagnostic.h"
#include "frontend/source.h"

namespace lr {

inline constexpr int kMaxNestingDepth = 256;

auto Parse(const SourceFile& file, FileId id, DiagnosticSink& sink) -> ast::ModelFile;

}  // namespace lr
