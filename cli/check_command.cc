#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>

#include "cli/commands.h"
#include "cli/explanations.h"
#include "reports/codequality_report.h"
#include "reports/fingerprint.h"
#include "reports/json_report.h"
#include "reports/junit_report.h"
#include "reports/sarif_report.h"
#include "reports/text_report.h"

namespace lr {
namespace {

bool ReadBaseline(const std::string& path, std::set<std::string>& fingerprints,
                  std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot read baseline `" + path + "`";
    return false;
  }
  const auto json = nlohmann::json::parse(in, nullptr, false);
  if (json.is_discarded() || !json.contains("fingerprints") || !json["fingerprints"].is_array()) {
    error = "baseline `" + path + "` is not a lightrocks baseline (JSON with `fingerprints`)";
    return false;
  }
  for (const auto& item : json["fingerprints"]) {
    if (item.is_string()) fingerprints.insert(item.get<std::string>());
  }
  return true;
}

}  // namespace

int RunCheckCommand(const CheckCommandOptions& options, std::ostream& out, std::ostream& err) {
  std::unique_ptr<CheckRun> run = RunCheck(options.check);
  for (const IoProblem& problem : run->io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  if (run->has_fatal_io_problem()) return 2;
  return EmitRun(*run, options, "", out, err);
}

int EmitRun(CheckRun& run_ref, const CheckCommandOptions& options, const std::string& tables,
            std::ostream& out, std::ostream& err, const std::string& json_results) {
  CheckRun* run = &run_ref;

  if (!options.write_baseline.empty()) {
    std::set<std::string> fingerprints;
    for (const Diagnostic& d : run->diagnostics) {
      fingerprints.insert(Fingerprint(d, run->models.sources));
    }
    nlohmann::ordered_json json{{"tool", "lightrocks"}, {"version", 1},
                                {"fingerprints", fingerprints}};
    std::ofstream file(options.write_baseline, std::ios::binary | std::ios::trunc);
    file << json.dump(2) << "\n";
    if (!file) {
      err << "lightrocks: error: cannot write baseline `" << options.write_baseline << "`\n";
      return 2;
    }
    // Recording the findings is the run's job: they are accepted, not failures (exit 0).
    const std::size_t count = run->diagnostics.size();
    out << "wrote baseline " << options.write_baseline << " with " << count << " finding"
        << (count == 1 ? "" : "s") << "\n";
    return 0;
  }
  if (!options.baseline.empty()) {
    std::set<std::string> known;
    std::string error;
    if (!ReadBaseline(options.baseline, known, error)) {
      err << "lightrocks: error: " << error << "\n";
      return 2;
    }
    std::erase_if(run->diagnostics, [&](const Diagnostic& d) {
      return known.contains(Fingerprint(d, run->models.sources));
    });
  }

  std::ostringstream report;
  switch (options.format) {
    case OutputFormat::kText:
      report << RenderText(run->diagnostics, run->models.sources, {options.color});
      report << tables;
      report << "checked " << run->requested_files << " file"
             << (run->requested_files == 1 ? "" : "s") << ": " << SummaryLine(run->diagnostics)
             << "\n";
      break;
    case OutputFormat::kJson:
      if (json_results.empty()) {
        report << RenderJson(run->diagnostics, run->models.sources, run->requested_files);
      } else {
        auto json = nlohmann::ordered_json::parse(
            RenderJson(run->diagnostics, run->models.sources, run->requested_files));
        json["results"] = nlohmann::ordered_json::parse(json_results);
        report << json.dump(2) << "\n";
      }
      break;
    case OutputFormat::kSarif: {
      std::vector<RuleHelp> help;
      for (const Explanation& e : AllExplanations()) help.push_back({e.code, e.markdown});
      report << RenderSarif(run->diagnostics, run->models.sources, help);
      break;
    }
    case OutputFormat::kJunit:
      report << RenderJunit(run->diagnostics, run->models);
      break;
    case OutputFormat::kCodeQuality:
      report << RenderCodeQuality(run->diagnostics, run->models.sources);
      break;
  }
  if (options.output.empty()) {
    out << report.str();
  } else {
    std::ofstream file(options.output, std::ios::binary | std::ios::trunc);
    file << report.str();
    if (!file) {
      err << "lightrocks: error: cannot write `" << options.output << "`\n";
      return 2;
    }
    if (options.format != OutputFormat::kText) {
      out << "checked " << run->requested_files << " files: " << SummaryLine(run->diagnostics)
          << " (report in " << options.output << ")\n";
    }
  }
  const bool failed = std::any_of(run->diagnostics.begin(), run->diagnostics.end(),
                                  [&](const Diagnostic& d) {
                                    return d.severity == Severity::kError ||
                                           (options.werror && d.severity == Severity::kWarning);
                                  });
  return failed ? 1 : 0;
}

}  // namespace lr
