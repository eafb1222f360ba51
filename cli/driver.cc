#include "cli/driver.h"

#include <algorithm>
#include <filesystem>

#include "analysis/net_analysis.h"
#include "analysis/resolve.h"
#include "frontend/symbol_table.h"

namespace lr {

CheckOptions CheckOptionsFor(std::vector<std::string> paths, std::vector<std::string> roots,
                             std::string workcell) {
  CheckOptions options;
  options.paths = std::move(paths);
  options.roots = std::move(roots);
  options.workcell = std::move(workcell);
  return options;
}

bool CheckRun::has_fatal_io_problem() const {
  return std::any_of(io_problems.begin(), io_problems.end(),
                     [](const IoProblem& p) { return p.fatal; });
}

std::size_t CheckRun::error_count() const {
  return static_cast<std::size_t>(
      std::count_if(diagnostics.begin(), diagnostics.end(),
                    [](const Diagnostic& d) { return d.severity == Severity::kError; }));
}

std::unique_ptr<CheckRun> RunCheck(const CheckOptions& options) {
  auto run = std::make_unique<CheckRun>();
  DiagnosticSink sink(options.error_limit);
  LoadOptions load;
  load.paths = options.paths;
  load.roots = options.roots;
  load.exclude = options.exclude;
  if (!options.workcell.empty()) load.extra_files.push_back(options.workcell);
  run->models = LoadModels(load, sink);
  run->io_problems = run->models.io_problems;

  run->symbols = std::make_unique<SymbolTable>(SymbolTable::Build(run->models, sink));
  const SymbolTable& symbols = *run->symbols;
  std::map<std::string, Span> poses;
  ResolveOptions resolve;
  if (!options.workcell.empty()) {
    for (const LoadedFile& file : run->models.files) {
      const auto* cell = std::get_if<ast::Workcell>(&file.ast.model);
      if (cell == nullptr) continue;
      // The workcell given on the command line, wherever it was found.
      if (file.display_path == options.workcell ||
          std::filesystem::path(file.display_path).lexically_normal() ==
              std::filesystem::path(options.workcell).lexically_normal()) {
        poses = TaughtPoses(*cell);
        resolve.poses = &poses;
      }
    }
  }
  run->program = std::make_unique<Program>(Resolve(run->models, symbols, resolve, sink));
  run->program->poses = nullptr;  // `poses` lives only in this function
  AnalyzeNets(*run->program, sink);

  std::vector<bool> requested(run->models.sources.size(), false);
  for (const LoadedFile& file : run->models.files) {
    if (file.requested) {
      requested[file.id] = true;
      ++run->requested_files;
    }
  }
  std::vector<Diagnostic> findings = sink.Take();
  std::erase_if(findings, [&](const Diagnostic& d) { return d.span.valid() && !requested[d.span.file]; });
  AdoptFindings(*run, std::move(findings), options);
  return run;
}

void AdoptFindings(CheckRun& run, std::vector<Diagnostic> findings, const CheckOptions& options) {
  for (Diagnostic& d : findings) {
    if (auto it = options.severity.find(d.code); it != options.severity.end()) {
      if (!it->second) continue;  // turned off
      d.severity = *it->second;
    }
    run.diagnostics.push_back(std::move(d));
  }
  SortDiagnostics(run.diagnostics, run.models.sources);
}

}  // namespace lr
