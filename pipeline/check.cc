#include "pipeline/check.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "analysis/net_analysis.h"
#include "analysis/resolve.h"
#include "pipeline/srdf_poses.h"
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

std::uint64_t NextRunId() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1);
}

std::optional<std::vector<bool>> CheckRun::RecheckedSince(std::uint64_t since) const {
  if (since == 0) return std::nullopt;
  std::vector<bool> files(models.files.size(), false);
  for (const RecheckStep* step = history.get(); step != nullptr; step = step->earlier.get()) {
    for (std::size_t file : step->files) {
      if (file < files.size()) files[file] = true;
    }
    if (step->from == since) return files;
  }
  return std::nullopt;
}

std::unique_ptr<CheckRun> RunCheck(const CheckOptions& options) {
  auto run = std::make_unique<CheckRun>();
  run->id = NextRunId();
  DiagnosticSink sink(options.error_limit);
  LoadOptions load;
  load.paths = options.paths;
  load.roots = options.roots;
  load.exclude = options.exclude;
  load.overlays = options.overlays;
  load.parse_cache = options.parse_cache;
  if (!options.workcell.empty()) load.extra_files.push_back(options.workcell);
  run->models = LoadModels(load, sink);
  run->io_problems = run->models.io_problems;
  run->phases.load = sink.diagnostics();

  run->symbols = std::make_unique<SymbolTable>(SymbolTable::Build(run->models, sink));
  run->phases.symbols.assign(sink.diagnostics().begin() + static_cast<std::ptrdiff_t>(run->phases.load.size()),
                             sink.diagnostics().end());
  const std::size_t before_analysis = sink.diagnostics().size();
  ResolveOptions resolve;
  // The workcell given on the command line, however it was spelled and wherever it was found.
  run->workcell_file = options.workcell.empty() ? std::nullopt
                                                : FindLoadedFile(run->models, options.workcell);
  if (run->workcell_file) {
    const LoadedFile& file = run->models.files[*run->workcell_file];
    if (const auto* cell = std::get_if<ast::Workcell>(&file.ast->model)) {
      run->poses = std::make_unique<std::map<std::string, Span>>(TaughtPoses(*cell));
      // `verify` makes the SRDF's group states taught poses: they are no LR109 either.
      AddSrdfGroupStates(*cell, file.display_path, options.overlays, *run->poses);
      resolve.poses = run->poses.get();
    }
  }
  run->program = std::make_unique<Program>(Resolve(run->models, *run->symbols, resolve, sink));
  run->nets = AnalyzeNets(*run->program, sink);
  run->phases.analysis.assign(sink.diagnostics().begin() + static_cast<std::ptrdiff_t>(before_analysis),
                              sink.diagnostics().end());
  ReportRequested(*run, sink.Take(), options);
  return run;
}

void ReportRequested(CheckRun& run, std::vector<Diagnostic> findings, const CheckOptions& options) {
  std::vector<bool> requested(run.models.sources.size(), false);
  run.requested_files = 0;
  for (const LoadedFile& file : run.models.files) {
    if (file.requested) {
      requested[file.id] = true;
      ++run.requested_files;
    }
  }
  std::erase_if(findings, [&](const Diagnostic& d) { return d.span.valid() && !requested[d.span.file]; });
  run.diagnostics.clear();
  AdoptFindings(run, std::move(findings), options);
}

std::filesystem::path CanonicalPath(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) {
    // A path the file system cannot resolve (a component is no folder, no permission): still
    // one form for one spelling.
    ec.clear();
    canonical = fs::absolute(path, ec);
    if (ec) canonical = path;
  }
  return canonical.lexically_normal();
}

std::optional<std::size_t> FindLoadedFile(const ModelSet& models, const std::string& path) {
  const std::filesystem::path wanted = CanonicalPath(path);
  for (std::size_t i = 0; i < models.files.size(); ++i) {
    if (CanonicalPath(models.files[i].display_path) == wanted) return i;
  }
  return std::nullopt;
}

std::optional<std::string> ReadSource(const SourceOverlays* overlays, const std::string& path) {
  if (overlays != nullptr) {
    if (const std::string* text = overlays->Find(path)) return *text;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

const ModelSymbol* FindWorkcell(const CheckRun& run, const std::string& path) {
  const std::optional<std::size_t> index = FindLoadedFile(run.models, path);
  if (!index || run.symbols == nullptr) return nullptr;
  const ModelSymbol* model = run.symbols->ModelOfFile(*index);
  return model != nullptr && model->kind == ast::ModelKind::kWorkcell ? model : nullptr;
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
