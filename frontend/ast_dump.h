#pragma once
/// A span-free, one-line-per-node dump of a syntax tree. Two trees are structurally equal iff
/// their dumps are equal; tests use it to prove that `parse(print(m))` equals `parse(m)`.

#include <string>

#include "frontend/ast.h"

namespace lr {

std::string DumpAst(const ast::ModelFile& file);
std::string DumpExpr(const ast::Expr& expr);

}  // namespace lr
