// `lightrocks report`: the flags become the pipeline's options (pipeline/report.h), and the
// gathered data is written as one HTML page (reports/html) with a one-line summary.
#include <chrono>
#include <ctime>
#include <fstream>
#include <ostream>

#include "cli/commands.h"
#include "pipeline/report.h"
#include "reports/html/html_report.h"

namespace lr {

int RunReportCommand(const ReportCommandOptions& options, std::ostream& out, std::ostream& err) {
  ReportOptions report;
  report.check = options.verify.check.check;
  if (!report.check.workcell.empty()) {
    std::optional<VerifyOptions> verify = ToVerifyOptions(options.verify, err);
    if (!verify) return 2;
    report.verify = std::move(*verify);
  } else {
    report.verify.min_clearance = options.verify.min_clearance_mm / 1000;
  }
  report.max_cycles = options.verify.max_cycles;
  report.scenario_path = options.verify.scenario;
  report.goals = options.goals;
  report.werror = options.verify.check.werror;
  report.title = options.title;
  report.config_path = options.config_path;
  if (options.timestamp) {
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char buffer[32];
    std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
    report.timestamp = buffer;
  }

  const ReportResult result = GatherReport(report);
  for (const IoProblem& problem : result.run->io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  if (result.problem == ReportProblem::kIo) return 2;
  if (!result.ok()) {
    err << "lightrocks: error: " << result.problem_message << "\n";
    return 2;
  }

  const std::string page = html::RenderHtmlReport(result.data);
  std::ofstream file(options.output, std::ios::binary | std::ios::trunc);
  file << page;
  file.close();
  if (!file) {
    err << "lightrocks: error: cannot write `" << options.output << "`\n";
    return 2;
  }
  std::size_t counts[3] = {0, 0, 0};
  for (const Diagnostic& d : result.run->diagnostics) ++counts[static_cast<int>(d.severity)];
  auto count = [](std::size_t n, const char* what) {
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
  };
  out << "wrote " << options.output << " (" << page.size()
      << " bytes): " << count(result.data.nets.size(), "net") << ", " << count(counts[2], "error")
      << ", " << count(counts[1], "warning") << ", " << count(counts[0], "note") << "; gate "
      << (result.data.gate_passed ? "passed" : "failed") << "\n";
  return result.data.gate_passed ? 0 : 1;
}

}  // namespace lr
