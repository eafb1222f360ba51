#pragma once
/// Pretty printer: one canonical layout for every model language (two-space indentation, one
/// item per line, single spaces around binary operators, minimal parentheses, `90 deg` with one
/// space). Comments are kept: own-line comments stay before the item they preceded, trailing
/// comments stay at the end of their item's line. Runs of blank lines become one blank line.
/// Printing is idempotent, and parsing the output gives the same tree (ast_dump.h).

#include <string>

#include "frontend/ast.h"
#include "frontend/source.h"

namespace lr {

/// @pre `file` parsed without syntax errors (the printer prints what the tree holds).
std::string PrintModelFile(const ast::ModelFile& file, const SourceFile& source);
std::string PrintExpr(const ast::Expr& expr);

}  // namespace lr
