// GatherReport (pipeline/report.h): the phases' results into the page's data. How nets,
// findings, the replayed run and the clearance profiles become page data is in
// report_findings.cc and report_replay.cc (pipeline/report_gather.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include "pipeline/kinematic.h"
#include "pipeline/report.h"
#include "pipeline/report_gather.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "verification/verify.h"

namespace lr {
namespace {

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

// The actions the drawn nets use, by qualified name, each with its panel: the last level of
// the drill-down.
std::map<const ModelSymbol*, int> GatherActions(const CheckRun& run,
                                                const std::vector<const ModelSymbol*>& nets,
                                                ReportData& data) {
  std::set<const ModelSymbol*, bool (*)(const ModelSymbol*, const ModelSymbol*)> used(
      [](const ModelSymbol* a, const ModelSymbol* b) {
        return a->qualified_name < b->qualified_name;
      });
  for (const ModelSymbol* net : nets) {
    for (const ModelSymbol* node : run.program->info(net).node_models) {
      if (node != nullptr && node->kind == ast::ModelKind::kAction) used.insert(node);
    }
  }
  std::map<const ModelSymbol*, int> index;
  for (const ModelSymbol* action : used) {
    index[action] = static_cast<int>(data.actions.size());
    html::ActionInfo info;
    info.name = action->name;
    info.qualified_name = action->qualified_name;
    info.file = run.models.files[action->file_index].display_path;
    info.source = std::string(run.models.sources.file(action->file->file).text());
    if (const auto* decl = std::get_if<ast::Action>(&action->file->model)) {
      for (const ast::ExitRule& exit : decl->exits) {
        info.exits.push_back({exit.outcome.name, exit.likelihood_spelling});
      }
    }
    data.actions.push_back(std::move(info));
  }
  return index;
}

// Verify, the exhaustive simulation of every root and one replayed run per root, into the
// page's pose, motion and trace data; the action durations the simulation measured, for the
// analysis, as `analyze --workcell` measures them. False when the scenario cannot be read.
bool GatherKinematics(const ReportOptions& options, CheckRun& run, const ModelSymbol& workcell,
                      const std::map<const ModelSymbol*, int>& net_index, DiagnosticSink& sink,
                      ReportData& data, std::optional<std::map<std::string, double>>& durations,
                      std::string& problem) {
  std::optional<Scenario> scenario;
  if (!options.scenario_path.empty()) {
    std::optional<std::string> text = ReadSource(options.check.overlays, options.scenario_path);
    if (!text) {
      problem = "cannot read scenario `" + options.scenario_path + "`";
      return false;
    }
    const FileId file = run.models.sources.Add(options.scenario_path, std::move(*text));
    scenario = ParseScenario(run.models.sources, file, sink);
  }
  std::vector<bool> requested(run.models.sources.size(), false);
  for (const LoadedFile& file : run.models.files) requested[file.id] = file.requested;
  requested[run.models.files[workcell.file_index].id] = true;
  std::unique_ptr<KinematicCell> cell =
      BuildKinematicCell(*run.program, workcell, run.models.sources, sink, options.verify);
  VerifyReport report = Verify(*run.program, *cell, requested, sink);
  if (!cell->usable()) return true;
  SimOptions exhaustive;
  exhaustive.max_cycles = std::max(1, options.max_cycles);
  std::map<std::string, ReplayedMotion> replayed;
  std::map<std::string, ObjectLayout> held_layouts;
  const std::vector<const ModelSymbol*> roots = SimulationRoots(*run.program, requested);
  for (std::size_t r = 0; r < roots.size(); ++r) {
    SimulationReport simulated = Simulate(*run.program, *roots[r], *cell, sink, exhaustive);
    for (MotionRow& row : simulated.motions) report.motions.push_back(std::move(row));
    // The replayed run: the scenario's outcomes for the first root when one is given, else the
    // first possible outcome at every branch. Its findings repeat verify's.
    SimOptions traced = exhaustive;
    traced.trace = true;
    traced.mode = SimOptions::Mode::kFirst;
    std::string mode = "first outcome at every branch";
    DiagnosticSink scratch;
    DiagnosticSink* trace_sink = &scratch;
    if (scenario && r == 0) {
      traced.mode = SimOptions::Mode::kScenario;
      traced.scenario = &*scenario;
      mode = "scenario " + options.scenario_path;
      trace_sink = &sink;  // LR614: the scenario does not fit
    }
    const SimulationReport run_trace = Simulate(*run.program, *roots[r], *cell, *trace_sink, traced);
    data.traces.push_back(report::TraceOf(run_trace, *cell, *roots[r], *run.program, net_index,
                                          mode, replayed, held_layouts));
  }
  for (const PoseRow& row : report.poses) data.poses.push_back(report::PoseRowOf(row));
  for (const MotionRow& row : report.motions) {
    data.motions.push_back(report::MotionRowOf(row, *cell, replayed, held_layouts));
  }
  durations = SimulatedActionDurations(run, options.check.workcell, options.max_cycles, sink);
  return true;
}

html::NetProbability ProbabilityOf(const NetProbabilities& p) {
  html::NetProbability out;
  out.net = p.model->qualified_name;
  out.solved = p.solved;
  out.error = p.error;
  out.outcomes = p.outcomes;
  out.stuck = p.stuck;
  out.livelock = p.livelock;
  if (std::isfinite(p.expected_time)) out.expected_time = p.expected_time;
  out.success_probability = p.success_probability;
  out.success = p.success;
  return out;
}

// What the run used, in the order the page lists it.
std::vector<std::pair<std::string, std::string>> ConfigRows(const ReportOptions& options) {
  const CheckOptions& check = options.check;
  std::vector<std::pair<std::string, std::string>> rows;
  rows.push_back({"configuration", options.config_path.empty() ? "(none)" : options.config_path});
  rows.push_back(
      {"model roots", check.roots.empty() ? "(the given folders)" : Join(Distinct(check.roots))});
  rows.push_back({"workcell", check.workcell.empty() ? "(none)" : check.workcell});
  if (!check.workcell.empty()) {
    const VerifyOptions& v = options.verify;
    rows.push_back({"minimum clearance", FormatG(v.min_clearance * 1000) + " mm"});
    rows.push_back({"joint-limit margin", FormatG(v.joint_limit_margin * 180 / std::numbers::pi) + " deg"});
    rows.push_back({"collision-check resolution", FormatG(v.resolution * 1000) + " mm"});
    if (v.motions == MotionChecking::kCertified) {
      rows.push_back({"motion checking", "certified by conservative advancement"});
    }
    rows.push_back({"planning budget", std::to_string(v.plan_iterations) + " iterations"});
    rows.push_back({"cycle bound K", std::to_string(options.max_cycles)});
    rows.push_back({"scenario", options.scenario_path.empty() ? "(none)" : options.scenario_path});
  }
  const Thresholds& t = options.goals.thresholds;
  rows.push_back({"min success probability",
                  t.min_success_probability ? FormatG(*t.min_success_probability) : "(none)"});
  rows.push_back({"max expected cycle time", t.max_expected_cycle_time.value_or("(none)")});
  std::vector<std::string> severities;
  for (const auto& [code, severity] : check.severity) {
    severities.push_back(std::string(Info(code).name) + "=" +
                         (severity ? std::string(SeverityName(*severity)) : "off"));
  }
  rows.push_back({"severity overrides", severities.empty() ? "(none)" : Join(severities)});
  return rows;
}

}  // namespace

ReportOptions ReportOptionsFor(std::vector<std::string> paths, std::vector<std::string> roots,
                               std::string workcell) {
  KinematicOptions kinematic =
      KinematicOptionsFor(std::move(paths), std::move(roots), std::move(workcell));
  ReportOptions options;
  options.check = std::move(kinematic.check);
  options.verify = std::move(kinematic.verify);
  return options;
}

ReportResult GatherReport(const ReportOptions& options) {
  const CheckOptions& check = options.check;
  ReportResult result;
  result.run = RunCheck(check);
  if (result.run->has_fatal_io_problem()) {
    result.problem = ReportProblem::kIo;
    return result;
  }
  CheckRun& run = *result.run;
  ReportData& data = result.data;
  data.version = LR_VERSION;
  data.inputs = check.paths;
  data.title = options.title.empty() ? report::DefaultTitle(run, check.paths, check.workcell)
                                     : options.title;
  data.files_checked = run.requested_files;
  data.min_clearance = options.verify.min_clearance;
  data.gate_rule = options.werror ? "errors and warnings fail" : "errors fail";
  data.timestamp = options.timestamp;

  const std::vector<const ModelSymbol*> nets = report::NetsToDraw(run);
  std::map<const ModelSymbol*, int> net_index;
  for (std::size_t k = 0; k < nets.size(); ++k) net_index[nets[k]] = static_cast<int>(k);
  const std::map<const ModelSymbol*, int> action_index = GatherActions(run, nets, data);
  std::vector<std::vector<report::EdgeSpan>> edge_spans(nets.size());
  for (std::size_t k = 0; k < nets.size(); ++k) {
    data.nets.push_back(report::NetGraphOf(run, *nets[k], net_index, action_index, edge_spans[k]));
  }

  DiagnosticSink sink;
  std::optional<std::map<std::string, double>> durations;
  if (!check.workcell.empty()) {
    const ModelSymbol* workcell = FindWorkcell(run, check.workcell);
    if (workcell == nullptr && run.error_count() == 0) {
      result.problem = ReportProblem::kNoWorkcell;
      result.problem_message =
          "`" + check.workcell + "` holds no workcell (give it among the paths too)";
      return result;
    }
    data.workcell = check.workcell;
    if (workcell != nullptr) {
      if (auto value = run.program->workcells.find(workcell); value != run.program->workcells.end()) {
        data.compliant_contacts = report::CompliantContacts(value->second);
      }
      if (!GatherKinematics(options, run, *workcell, net_index, sink, data, durations,
                            result.problem_message)) {
        result.problem = ReportProblem::kScenarioUnreadable;
        return result;
      }
    }
  }

  for (const NetProbabilities& p :
       AnalyzeRequestedNets(run, options.goals, nullptr, durations ? &*durations : nullptr, sink)) {
    data.probabilities.push_back(ProbabilityOf(p));
  }

  AdoptFindings(run, sink.Take(), check);
  std::size_t warnings = 0;
  for (std::size_t i = 0; i < run.diagnostics.size(); ++i) {
    const Diagnostic& d = run.diagnostics[i];
    warnings += d.severity == Severity::kWarning;
    html::Finding finding = report::FindingOf(d, run.models.sources);
    report::AttachFinding(nets, edge_spans, data.nets, d, static_cast<int>(i), finding);
    for (const auto& [action, a] : action_index) {
      if (d.span.valid() && d.span.file == action->file->file) {
        data.actions[a].findings.push_back(static_cast<int>(i));
      }
    }
    data.findings.push_back(std::move(finding));
  }
  data.gate_passed = run.error_count() == 0 && (!options.werror || warnings == 0);
  data.config = ConfigRows(options);
  return result;
}

}  // namespace lr
