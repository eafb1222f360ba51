#include <filesystem>
#include <ostream>

#include "analysis/statechart.h"
#include "cli/commands.h"
#include "reports/statechart_report.h"
#include "reports/text_report.h"

namespace lr {

int RunStatechartCommand(const StatechartCommandOptions& options, std::ostream& out,
                         std::ostream& err) {
  namespace fs = std::filesystem;
  CheckOptions check;
  check.roots = options.roots;
  const bool is_file = fs::is_regular_file(options.model);
  check.paths = is_file ? std::vector<std::string>{options.model} : options.roots;
  if (check.paths.empty()) check.paths.push_back(".");
  std::unique_ptr<CheckRun> run = RunCheck(check);
  for (const IoProblem& problem : run->io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  if (run->has_fatal_io_problem()) return 2;
  const ModelSymbol* model = nullptr;
  if (is_file) {
    if (const auto index = FindLoadedFile(run->models, options.model)) {
      model = run->symbols->ModelOfFile(*index);
    }
  } else {
    model = run->symbols->FindModel(options.model);
  }
  if (model == nullptr) {
    err << "lightrocks: error: no model `" << options.model << "` on the model path\n";
    return 2;
  }
  if (model->kind != ast::ModelKind::kSkill && model->kind != ast::ModelKind::kTask &&
      model->kind != ast::ModelKind::kProcess) {
    err << "lightrocks: error: `" << model->qualified_name << "` is "
        << (model->kind == ast::ModelKind::kAction ? "an " : "a ") << Spelling(model->kind)
        << "; statecharts are made of skills, tasks and processes\n";
    return 2;
  }
  // A statechart of a model with errors would be a statechart of something else.
  std::vector<Diagnostic> errors;
  for (const Diagnostic& d : run->diagnostics) {
    if (d.severity == Severity::kError) errors.push_back(d);
  }
  if (!errors.empty()) {
    err << RenderText(errors, run->models.sources, {options.color});
    return 1;
  }
  const Statechart chart = BuildStatechart(*run->program, *model);
  out << (options.format == "dot" ? StatechartDot(chart)
                                  : StatechartJson(chart, run->models.sources));
  return 0;
}

}  // namespace lr
