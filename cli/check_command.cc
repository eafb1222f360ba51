#include <ostream>

#include "cli/commands.h"
#include "reports/json_report.h"
#include "reports/text_report.h"

namespace lr {

int RunCheckCommand(const CheckCommandOptions& options, std::ostream& out, std::ostream& err) {
  std::unique_ptr<CheckRun> run = RunCheck(options.check);
  for (const IoProblem& problem : run->io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  if (run->has_fatal_io_problem()) return 2;
  switch (options.format) {
    case OutputFormat::kText:
      out << RenderText(run->diagnostics, run->models.sources, {options.color});
      out << "checked " << run->requested_files << " file" << (run->requested_files == 1 ? "" : "s")
          << ": " << SummaryLine(run->diagnostics) << "\n";
      break;
    case OutputFormat::kJson:
      out << RenderJson(run->diagnostics, run->models.sources, run->requested_files);
      break;
  }
  return run->error_count() > 0 ? 1 : 0;
}

}  // namespace lr
