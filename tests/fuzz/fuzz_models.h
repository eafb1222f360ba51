#pragma once
// What the six model-language fuzz targets (fuzz_cd.cc … fuzz_workcell.cc) share: the input is
// one model file of one language, checked beside a small library of shipped models (the robot
// API, the domain types, an action and a skill using it at a taught pose), all held in memory,
// so that no input touches the disk.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "analysis/program.h"
#include "frontend/ast.h"
#include "frontend/loader.h"
#include "frontend/symbol_table.h"

namespace lr::fuzz {

/// Where the library lies: a folder that exists in memory only.
inline constexpr std::string_view kLibraryRoot = "/lightrocks-fuzz/models";
/// Where an input that stands in for no library file lies: a second model root, after the
/// library's, so that the library's files keep their file ids (and their cached syntax trees)
/// whatever the input's path.
inline constexpr std::string_view kInputRoot = "/lightrocks-fuzz/input";

/// The path the input of `kind` gets: after the package and model name it declares (found by a
/// scan of the text, not by the lexer), so that an input declaring `skill MoveHome` in package
/// `assembly.common` stands in for the library's `MoveHome.skill` as an editor's buffer does.
/// Any other input lies under kInputRoot, by its package and name as well; `Fuzz` with the
/// language's extension at that root when it declares neither.
std::string InputPath(ast::ModelKind kind, std::string_view text);

/// The check of `lightrocks check` (load, symbol table, resolve with the taught poses of a
/// workcell input, net analyses) on the library with the input beside it, then the
/// probabilistic analysis of `lightrocks analyze` and, when nothing is in error, the statechart
/// IR of the input's net (of the library's skill when the input stands in for a model it uses).
/// Aborts when a finding points outside its file.
void CheckModel(ast::ModelKind kind, const std::uint8_t* data, std::size_t size);

/// The screwing case study with every model it uses, loaded and checked once per process, for
/// the targets whose input is no model (the outcome statistics).
struct CheckedLibrary {
  ModelSet models;
  std::unique_ptr<SymbolTable> symbols;
  std::unique_ptr<Program> program;  // refers to `models` and `symbols`
  const ModelSymbol* process = nullptr;  // assembly.screwing.ScrewAssembly
};
const CheckedLibrary& TheCheckedLibrary();

}  // namespace lr::fuzz
