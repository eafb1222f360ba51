#include "pipeline/analyze.h"

#include <algorithm>
#include <set>

namespace lr {
namespace {

bool IsNet(ast::ModelKind kind) {
  return kind == ast::ModelKind::kSkill || kind == ast::ModelKind::kTask ||
         kind == ast::ModelKind::kProcess;
}

// Whether statistics path `path` (`Root/instance/…/action`) names an action instance of one of
// the analysed nets: its first part is a net's name, and the instance names lead down from it
// to an action.
bool NamesActionInstance(const CheckRun& run, const std::vector<NetProbabilities>& nets,
                         const std::string& path) {
  const std::string root = path.substr(0, path.find('/'));
  for (const NetProbabilities& r : nets) {
    if (r.model->name != root) continue;
    const ModelSymbol* model = r.model;
    std::size_t at = root.size();
    while (model != nullptr && at < path.size()) {
      const std::size_t next = path.find('/', at + 1);
      const std::string name =
          path.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1);
      const auto* net = std::get_if<ast::Net>(&model->file->model);
      const ModelSymbol* child = nullptr;
      if (net != nullptr) {
        for (std::size_t n = 0; n < net->nodes.size(); ++n) {
          if (net->nodes[n].name.name == name) child = run.program->info(model).node_models[n];
        }
      }
      model = child;
      at = next == std::string::npos ? path.size() : next;
    }
    if (model != nullptr && model->kind == ast::ModelKind::kAction) return true;
  }
  return false;
}

}  // namespace

ProbabilityOptions ProbabilityOptionsFor(const AnalysisGoals& goals) {
  ProbabilityOptions probability;
  probability.default_success = goals.thresholds.success_outcomes;
  for (const auto& [name, t] : goals.process_thresholds) {
    if (!t.success_outcomes.empty()) probability.success_by_model[name] = t.success_outcomes;
  }
  probability.failure_paths = goals.failure_paths;
  return probability;
}

std::vector<NetProbabilities> AnalyzeRequestedNets(const CheckRun& run, const AnalysisGoals& goals,
                                                   const OutcomeStats* stats,
                                                   const std::map<std::string, double>* durations,
                                                   DiagnosticSink& sink) {
  ProbabilityOptions probability = ProbabilityOptionsFor(goals);
  probability.stats = stats;
  probability.simulated_durations = durations;
  ProbabilityAnalysis analysis(*run.program, sink, probability);
  std::set<const ModelSymbol*> used;  // by another requested net
  for (const ModelSymbol& model : run.symbols->models()) {
    if (!run.models.files[model.file_index].requested) continue;
    for (const ModelSymbol* node : run.program->info(&model).node_models) {
      if (node != nullptr && node != &model) used.insert(node);
    }
  }
  std::vector<NetProbabilities> results;
  for (const ModelSymbol& model : run.symbols->models()) {
    if (!IsNet(model.kind) || !run.models.files[model.file_index].requested) continue;
    results.push_back(analysis.Analyze(model));
    const auto own = goals.process_thresholds.find(model.name);
    if (used.contains(&model) && own == goals.process_thresholds.end()) continue;
    Gate gate;
    gate.min_success_probability = goals.thresholds.min_success_probability;
    gate.max_expected_time = goals.thresholds.max_expected_cycle_seconds;
    if (own != goals.process_thresholds.end()) {
      if (own->second.min_success_probability) {
        gate.min_success_probability = own->second.min_success_probability;
      }
      if (own->second.max_expected_cycle_seconds) {
        gate.max_expected_time = own->second.max_expected_cycle_seconds;
      }
    }
    CheckGate(results.back(), gate, sink);
  }
  std::sort(results.begin(), results.end(), [](const NetProbabilities& a, const NetProbabilities& b) {
    return a.model->qualified_name < b.model->qualified_name;
  });
  return results;
}

AnalyzeResult RunAnalysis(const AnalyzeOptions& options, const DurationSource& durations) {
  AnalyzeResult result;
  result.run = RunCheck(options.check);
  CheckRun& run = *result.run;
  if (run.has_fatal_io_problem()) {
    result.problem = AnalyzeProblem::kIo;
    return result;
  }
  DiagnosticSink sink(options.check.error_limit);
  std::optional<OutcomeStats> stats;
  if (!options.outcome_stats.empty()) {
    std::optional<std::string> text = ReadSource(options.check.overlays, options.outcome_stats);
    if (!text) {
      result.problem = AnalyzeProblem::kStatsUnreadable;
      result.problem_message = "cannot read outcome statistics `" + options.outcome_stats + "`";
      return result;
    }
    const FileId file = run.models.sources.Add(options.outcome_stats, std::move(*text));
    stats = ParseOutcomeStats(run.models.sources, file, sink);
  }
  std::optional<std::map<std::string, double>> simulated;
  if (durations) {
    simulated = durations(run, sink);
    if (!simulated) {
      result.problem = AnalyzeProblem::kNoDurations;
      result.problem_message = "`" + options.check.workcell + "` holds no workcell (give it among the paths too)";
      return result;
    }
  }
  result.nets = AnalyzeRequestedNets(run, options.goals, stats ? &*stats : nullptr,
                                     simulated ? &*simulated : nullptr, sink);
  if (stats) {
    for (const auto& [path, counts] : stats->by_path) {
      if (counts.empty() || NamesActionInstance(run, result.nets, path)) continue;
      Diagnostic& d = sink.Report(Code::LR504, counts.front().span,
                                  "`" + path + "` names no action instance of an analysed net");
      d.help = "a path is the analysed model's name, then instance names down to an action";
    }
  }
  AdoptFindings(run, sink.Take(), options.check);
  return result;
}

}  // namespace lr
