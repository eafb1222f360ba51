#pragma once
/// The `check` pipeline as a function, so the CLI and the tests run the same code:
/// load → symbol table → resolve → findings of the requested files, sorted.

#include <memory>
#include <string>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/loader.h"

namespace lr {

struct CheckOptions {
  std::vector<std::string> paths;
  std::vector<std::string> roots;
  std::string workcell;  // `--workcell FILE`: taught poses checked (LR109)
  std::uint32_t error_limit = 100;
};

struct CheckRun {
  ModelSet models;
  std::vector<Diagnostic> diagnostics;  // sorted, requested files only
  std::vector<IoProblem> io_problems;
  std::size_t requested_files = 0;

  bool has_fatal_io_problem() const;
  std::size_t error_count() const;
};

/// Runs the check. Never throws on bad input; I/O problems are in `io_problems`.
std::unique_ptr<CheckRun> RunCheck(const CheckOptions& options);

}  // namespace lr
