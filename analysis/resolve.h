#pragma once
/// Name resolution and the checks that need only resolved names: every model, type, interface,
/// method, node, outcome, parameter and taught-pose reference of every file (LR101–LR109), the
/// duplicate definitions inside models (LR102), the layer rules (LR201–LR208) and the types
/// and units of every expression (LR301, LR302, LR304–LR307).

#include <map>
#include <string>
#include <vector>

#include "analysis/program.h"
#include "frontend/diagnostic.h"
#include "frontend/loader.h"
#include "frontend/symbol_table.h"

namespace lr {

struct ResolveOptions {
  /// Taught poses of the `--workcell` (name → span of its `pose` item); null: not checked.
  const std::map<std::string, Span>* poses = nullptr;
  /// A re-check: the program of an earlier check whose symbol table has the same declarations,
  /// and the models (parallel to the symbol table) to resolve again. The others are taken over
  /// from `previous` (Program::AdoptResolved) and report nothing; their findings are the
  /// earlier check's. Null: resolve everything.
  const Program* previous = nullptr;
  const std::vector<bool>* redo = nullptr;
};

auto Resolve(const ModelSet& models, const SymbolTable& symbols, const ResolveOptions& options,
             DiagnosticSink& sink) -> Program;

/// The taught poses of a workcell, for ResolveOptions.
std::map<std::string, Span> TaughtPoses(const ast::Workcell& workcell);

}  // namespace lr
