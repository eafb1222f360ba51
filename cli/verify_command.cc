#include <filesystem>
#include <numbers>
#include <ostream>

#include "cli/commands.h"
#include "verification/verify.h"

namespace lr {

int RunVerifyCommand(const VerifyCommandOptions& options, std::ostream& out, std::ostream& err) {
  namespace fs = std::filesystem;
  std::unique_ptr<CheckRun> run = RunCheck(options.check.check);
  for (const IoProblem& problem : run->io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  if (run->has_fatal_io_problem()) return 2;
  const ModelSymbol* workcell = nullptr;
  const fs::path wanted = fs::absolute(options.check.check.workcell).lexically_normal();
  for (std::size_t i = 0; i < run->models.files.size(); ++i) {
    if (fs::absolute(run->models.files[i].display_path).lexically_normal() == wanted) {
      const ModelSymbol* model = run->symbols->ModelOfFile(i);
      if (model && model->kind == ast::ModelKind::kWorkcell) workcell = model;
    }
  }
  if (workcell == nullptr) {
    err << "lightrocks: error: `" << options.check.check.workcell << "` holds no workcell\n";
    return 2;
  }
  VerifyOptions verify;
  verify.min_clearance = options.min_clearance;
  verify.joint_limit_margin = options.joint_limit_margin_deg * std::numbers::pi / 180;
  verify.resolution = options.resolution;
  verify.plan_budget = options.plan_budget;
  for (const std::string& package : options.packages) {
    const auto eq = package.find('=');
    if (eq == std::string::npos) {
      err << "lightrocks: error: `--package " << package << "`: expected NAME=DIR\n";
      return 2;
    }
    verify.packages.push_back({package.substr(0, eq), package.substr(eq + 1)});
  }
  std::vector<bool> requested(run->models.sources.size(), false);
  for (const LoadedFile& file : run->models.files) requested[file.id] = file.requested;
  // The workcell's own findings (and its robot files) are reported too.
  requested[run->models.files[workcell->file_index].id] = true;
  DiagnosticSink sink;
  const VerifyReport report =
      Verify(*run->program, *workcell, requested, run->models.sources, sink, verify);
  for (Diagnostic& d : sink.Take()) {
    if (auto it = options.check.check.severity.find(d.code);
        it != options.check.check.severity.end()) {
      if (!it->second) continue;
      d.severity = *it->second;
    }
    run->diagnostics.push_back(std::move(d));
  }
  SortDiagnostics(run->diagnostics, run->models.sources);
  return EmitRun(*run, options.check, RenderVerifyTables(report), out, err);
}

}  // namespace lr
