// `lightrocks report`: runs check and analyze and, with a workcell, verify and simulate, gathers
// what they found into a ReportData and writes the HTML page (reports/html). The page is a pure
// function of that data; where the data comes from is here and in report_findings.cc and
// report_replay.cc (pipeline/report_gather.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <ostream>
#include <set>

#include "cli/commands.h"
#include "pipeline/report_gather.h"
#include "reports/html/html_report.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "verification/verify.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
using html::ReportData;
using report::ReplayedMotion;

std::string Join(const std::vector<std::string>& items, std::string_view separator = ", ") {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : std::string(separator)) + item;
  return out;
}

// The items once each, in first-seen order (`-I models` and the configuration may both name one).
std::vector<std::string> Distinct(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const std::string& item : items) {
    if (std::find(out.begin(), out.end(), item) == out.end()) out.push_back(item);
  }
  return out;
}

std::string FormatG(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

}  // namespace

int RunReportCommand(const ReportCommandOptions& options, std::ostream& out, std::ostream& err) {
  const CheckOptions& check = options.verify.check.check;
  std::unique_ptr<CheckRun> run = RunCheck(check);
  for (const IoProblem& problem : run->io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  if (run->has_fatal_io_problem()) return 2;

  ReportData data;
  data.version = LR_VERSION;
  data.inputs = check.paths;
  data.title = options.title.empty() ? report::DefaultTitle(*run, check.paths, check.workcell)
                                      : options.title;
  data.files_checked = run->requested_files;
  data.min_clearance = options.verify.min_clearance_mm / 1000;
  data.gate_rule = options.verify.check.werror ? "errors and warnings fail" : "errors fail";
  if (options.timestamp) {
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char buffer[32];
    std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
    data.timestamp = buffer;
  }

  const std::vector<const ModelSymbol*> nets = report::NetsToDraw(*run);
  std::map<const ModelSymbol*, int> net_index;
  for (std::size_t k = 0; k < nets.size(); ++k) net_index[nets[k]] = static_cast<int>(k);
  // The actions the drawn nets use, for the last level of the drill-down.
  std::set<const ModelSymbol*, bool (*)(const ModelSymbol*, const ModelSymbol*)> used_actions(
      [](const ModelSymbol* a, const ModelSymbol* b) {
        return a->qualified_name < b->qualified_name;
      });
  for (const ModelSymbol* net : nets) {
    for (const ModelSymbol* node : run->program->info(net).node_models) {
      if (node != nullptr && node->kind == ast::ModelKind::kAction) used_actions.insert(node);
    }
  }
  std::map<const ModelSymbol*, int> action_index;
  for (const ModelSymbol* action : used_actions) {
    action_index[action] = static_cast<int>(data.actions.size());
    html::ActionInfo info;
    info.name = action->name;
    info.qualified_name = action->qualified_name;
    info.file = run->models.files[action->file_index].display_path;
    info.source = std::string(run->models.sources.file(action->file->file).text());
    if (const auto* decl = std::get_if<ast::Action>(&action->file->model)) {
      for (const ast::ExitRule& exit : decl->exits) {
        info.exits.push_back({exit.outcome.name, exit.likelihood_spelling});
      }
    }
    data.actions.push_back(std::move(info));
  }
  std::vector<std::vector<report::EdgeSpan>> edge_spans(nets.size());
  for (std::size_t k = 0; k < nets.size(); ++k) {
    data.nets.push_back(report::NetGraphOf(*run, *nets[k], net_index, action_index, edge_spans[k]));
  }

  DiagnosticSink sink;
  std::optional<std::map<std::string, double>> durations;
  if (!check.workcell.empty()) {
    const ModelSymbol* workcell = FindWorkcell(*run, check.workcell);
    if (workcell == nullptr && run->error_count() == 0) {
      err << "lightrocks: error: `" << check.workcell
          << "` holds no workcell (give it among the paths too)\n";
      return 2;
    }
    data.workcell = check.workcell;
    if (workcell != nullptr) {
      if (auto value = run->program->workcells.find(workcell); value != run->program->workcells.end()) {
        data.compliant_contacts = report::CompliantContacts(value->second);
      }
    }
    if (workcell != nullptr) {
      std::optional<VerifyOptions> converted = ToVerifyOptions(options.verify, err);
      if (!converted) return 2;
      const VerifyOptions& verify = *converted;
      std::optional<Scenario> scenario;
      if (!options.verify.scenario.empty()) {
        std::ifstream in(options.verify.scenario, std::ios::binary);
        if (!in) {
          err << "lightrocks: error: cannot read scenario `" << options.verify.scenario << "`\n";
          return 2;
        }
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const FileId file = run->models.sources.Add(options.verify.scenario, std::move(text));
        scenario = ParseScenario(run->models.sources, file, sink);
      }
      std::vector<bool> requested(run->models.sources.size(), false);
      for (const LoadedFile& file : run->models.files) requested[file.id] = file.requested;
      requested[run->models.files[workcell->file_index].id] = true;
      std::unique_ptr<KinematicCell> cell =
          BuildKinematicCell(*run->program, *workcell, run->models.sources, sink, verify);
      VerifyReport report = Verify(*run->program, *cell, requested, sink);
      if (cell->usable()) {
        SimOptions exhaustive;
        exhaustive.max_cycles = std::max(1, options.verify.max_cycles);
        std::map<std::string, ReplayedMotion> replayed;
        std::map<std::string, ObjectLayout> held_layouts;
        const std::vector<const ModelSymbol*> roots = SimulationRoots(*run->program, requested);
        for (std::size_t r = 0; r < roots.size(); ++r) {
          SimulationReport simulated = Simulate(*run->program, *roots[r], *cell, sink, exhaustive);
          for (MotionRow& row : simulated.motions) report.motions.push_back(std::move(row));
          // The replayed run: the scenario's outcomes for the first root when one is given,
          // else the first possible outcome at every branch. Its findings repeat verify's.
          SimOptions traced = exhaustive;
          traced.trace = true;
          traced.mode = SimOptions::Mode::kFirst;
          std::string mode = "first outcome at every branch";
          DiagnosticSink scratch;
          DiagnosticSink* trace_sink = &scratch;
          if (scenario && r == 0) {
            traced.mode = SimOptions::Mode::kScenario;
            traced.scenario = &*scenario;
            mode = "scenario " + options.verify.scenario;
            trace_sink = &sink;  // LR614: the scenario does not fit
          }
          const SimulationReport run_trace =
              Simulate(*run->program, *roots[r], *cell, *trace_sink, traced);
          data.traces.push_back(report::TraceOf(run_trace, *cell, *roots[r], *run->program, net_index, mode,
                                        replayed, held_layouts));
        }
        for (const PoseRow& row : report.poses) data.poses.push_back(report::PoseRowOf(row));
        for (const MotionRow& row : report.motions) {
          data.motions.push_back(report::MotionRowOf(row, *cell, replayed, held_layouts));
        }
        // Action durations for the probabilistic analysis, as `analyze --workcell` measures
        // them.
        DurationProvider provider = SimulatedDurations(options.verify, err);
        bool ok = true;
        durations = provider(*run, sink, ok);
      }
    }
  }

  std::vector<NetProbabilities> probabilities = RunProbabilityAnalysis(
      *run, options.analyze, nullptr, durations ? &*durations : nullptr, sink);
  std::sort(probabilities.begin(), probabilities.end(),
            [](const NetProbabilities& a, const NetProbabilities& b) {
              return a.model->qualified_name < b.model->qualified_name;
            });
  for (const NetProbabilities& p : probabilities) {
    html::NetProbability out_p;
    out_p.net = p.model->qualified_name;
    out_p.solved = p.solved;
    out_p.error = p.error;
    out_p.outcomes = p.outcomes;
    out_p.stuck = p.stuck;
    out_p.livelock = p.livelock;
    if (std::isfinite(p.expected_time)) out_p.expected_time = p.expected_time;
    out_p.success_probability = p.success_probability;
    out_p.success = p.success;
    data.probabilities.push_back(std::move(out_p));
  }

  AdoptFindings(*run, sink.Take(), check);
  for (std::size_t i = 0; i < run->diagnostics.size(); ++i) {
    const Diagnostic& d = run->diagnostics[i];
    html::Finding finding = report::FindingOf(d, run->models.sources);
    report::AttachFinding(nets, edge_spans, data.nets, d, static_cast<int>(i), finding);
    for (const auto& [action, a] : action_index) {
      if (d.span.valid() && d.span.file == action->file->file) {
        data.actions[a].findings.push_back(static_cast<int>(i));
      }
    }
    data.findings.push_back(std::move(finding));
  }
  std::size_t warnings = 0;
  for (const Diagnostic& d : run->diagnostics) warnings += d.severity == Severity::kWarning;
  data.gate_passed = run->error_count() == 0 && (!options.verify.check.werror || warnings == 0);

  data.config.push_back(
      {"configuration", options.config_path.empty() ? "(none)" : options.config_path});
  data.config.push_back(
      {"model roots", check.roots.empty() ? "(the given folders)" : Join(Distinct(check.roots))});
  data.config.push_back({"workcell", check.workcell.empty() ? "(none)" : check.workcell});
  if (!check.workcell.empty()) {
    data.config.push_back(
        {"minimum clearance", FormatG(options.verify.min_clearance_mm) + " mm"});
    data.config.push_back(
        {"joint-limit margin", FormatG(options.verify.joint_limit_margin_deg) + " deg"});
    data.config.push_back(
        {"collision-check resolution", FormatG(options.verify.resolution_mm) + " mm"});
    if (options.verify.motions == "certified") {
      data.config.push_back({"motion checking", "certified by conservative advancement"});
    }
    data.config.push_back(
        {"planning budget", std::to_string(options.verify.plan_iterations) + " iterations"});
    data.config.push_back({"cycle bound K", std::to_string(options.verify.max_cycles)});
    data.config.push_back(
        {"scenario", options.verify.scenario.empty() ? "(none)" : options.verify.scenario});
  }
  const Thresholds& t = options.analyze.thresholds;
  data.config.push_back({"min success probability", t.min_success_probability
                                                        ? FormatG(*t.min_success_probability)
                                                        : "(none)"});
  data.config.push_back({"max expected cycle time", t.max_expected_cycle_time.value_or("(none)")});
  std::vector<std::string> severities;
  for (const auto& [code, severity] : check.severity) {
    severities.push_back(std::string(Info(code).name) + "=" +
                         (severity ? std::string(SeverityName(*severity)) : "off"));
  }
  data.config.push_back({"severity overrides", severities.empty() ? "(none)" : Join(severities)});

  const std::string page = html::RenderHtmlReport(data);
  std::ofstream file(options.output, std::ios::binary | std::ios::trunc);
  file << page;
  file.close();
  if (!file) {
    err << "lightrocks: error: cannot write `" << options.output << "`\n";
    return 2;
  }
  std::size_t counts[3] = {0, 0, 0};
  for (const Diagnostic& d : run->diagnostics) ++counts[static_cast<int>(d.severity)];
  auto count = [](std::size_t n, const char* what) {
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
  };
  out << "wrote " << options.output << " (" << page.size() << " bytes): " << count(data.nets.size(), "net")
      << ", " << count(counts[2], "error") << ", " << count(counts[1], "warning") << ", "
      << count(counts[0], "note") << "; gate " << (data.gate_passed ? "passed" : "failed") << "\n";
  return data.gate_passed ? 0 : 1;
}

}  // namespace lr
