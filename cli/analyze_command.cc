// `lightrocks analyze`: outcome probabilities, expected cycle time and expected action runs of
// every requested net (docs/probability.md), with the gates LR502 and LR503.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/outcome_stats.h"
#include "analysis/probability.h"
#include "cli/commands.h"
#include "reports/number_format.h"

namespace lr {
namespace {

using Json = nlohmann::ordered_json;

std::string Steps(const FailurePath& path) {
  std::string out;
  for (const std::string& step : path.steps) out += (out.empty() ? "" : " -> ") + step;
  return out + " -> " + path.end;
}

std::string DurationSources(const NetProbabilities& r) {
  return std::to_string(r.durations_simulated) + " simulated, " +
         std::to_string(r.durations_declared) + " from `duration`, " +
         std::to_string(r.durations_zero) + " zero";
}

std::string RenderText(const std::vector<NetProbabilities>& results) {
  std::string out;
  for (const NetProbabilities& r : results) {
    out += "\n" + std::string(Spelling(r.model->kind)) + " " + r.model->qualified_name;
    if (!r.solved) {
      out += ": not analysed (" + r.error + ")\n";
      continue;
    }
    out += "\n  outcomes:";
    for (const auto& [outcome, p] : r.outcomes) out += " " + outcome + " " + FormatNumber(p);
    if (r.stuck > 0) out += ", stuck " + FormatNumber(r.stuck);
    if (r.livelock > 0) out += ", never finishes " + FormatNumber(r.livelock);
    out += "\n  success (";
    for (std::size_t s = 0; s < r.success.size(); ++s) out += (s ? ", " : "") + r.success[s];
    out += "): " + FormatNumber(r.success_probability) + "\n";
    out += "  expected time: " + FormatNumber(r.expected_time, "%.4g") +
           (std::isinf(r.expected_time) ? "" : " s") + " (action durations: " + DurationSources(r) +
           ")\n";
    out += "  expected runs:";
    for (const auto& [action, count] : r.executions) out += " " + action + " " + FormatNumber(count, "%.4g") + ";";
    out += "\n";
    for (const FailurePath& path : r.failure_paths) {
      out += "  failure " + FormatNumber(path.probability, "%.4g") + ": " + Steps(path) + "\n";
    }
    if (!r.uniform_actions.empty()) {
      out += "  likelihoods assumed uniform:";
      for (const std::string& action : r.uniform_actions) out += " " + action;
      out += "\n";
    }
  }
  return out;
}

std::string RenderJson(const std::vector<NetProbabilities>& results) {
  Json nets = Json::array();
  for (const NetProbabilities& r : results) {
    Json net{{"model", r.model->qualified_name},
             {"kind", std::string(Spelling(r.model->kind))},
             {"solved", r.solved}};
    if (!r.solved) {
      net["error"] = r.error;
      nets.push_back(std::move(net));
      continue;
    }
    Json outcomes = Json::object();
    for (const auto& [outcome, p] : r.outcomes) outcomes[outcome] = p;
    net["outcomes"] = outcomes;
    net["stuck"] = r.stuck;
    net["never_finishes"] = r.livelock;
    net["success_outcomes"] = r.success;
    net["success_probability"] = r.success_probability;
    net["expected_time"] = std::isinf(r.expected_time) ? Json() : Json(r.expected_time);
    net["durations"] = {{"simulated", r.durations_simulated},
                        {"declared", r.durations_declared},
                        {"zero", r.durations_zero}};
    Json runs = Json::object();
    for (const auto& [action, count] : r.executions) runs[action] = count;
    net["expected_runs"] = runs;
    Json failures = Json::array();
    for (const FailurePath& path : r.failure_paths) {
      failures.push_back(Json{{"probability", path.probability}, {"steps", path.steps}, {"end", path.end}});
    }
    net["failure_paths"] = failures;
    net["uniform_likelihoods"] = r.uniform_actions;
    nets.push_back(std::move(net));
  }
  return Json{{"nets", nets}}.dump();
}

}  // namespace

std::vector<NetProbabilities> RunProbabilityAnalysis(const CheckRun& run_ref,
                                                     const AnalyzeCommandOptions& options,
                                                     const OutcomeStats* stats,
                                                     const std::map<std::string, double>* durations,
                                                     DiagnosticSink& sink) {
  const CheckRun* run = &run_ref;
  ProbabilityOptions probability;
  probability.stats = stats;
  probability.simulated_durations = durations;
  probability.default_success = options.thresholds.success_outcomes;
  for (const auto& [name, t] : options.process_thresholds) {
    if (!t.success_outcomes.empty()) probability.success_by_model[name] = t.success_outcomes;
  }
  probability.failure_paths = options.failure_paths;
  ProbabilityAnalysis analysis(*run->program, sink, probability);
  std::vector<NetProbabilities> results;
  // The gates apply to the requested nets no other requested net uses (the processes of a
  // library), and to every net with its own `[thresholds.NAME]` table.
  std::set<const ModelSymbol*> used;
  for (const ModelSymbol& model : run->symbols->models()) {
    if (!run->models.files[model.file_index].requested) continue;
    for (const ModelSymbol* node : run->program->info(&model).node_models) {
      if (node != nullptr && node != &model) used.insert(node);
    }
  }
  for (const ModelSymbol& model : run->symbols->models()) {
    const bool net = model.kind == ast::ModelKind::kSkill || model.kind == ast::ModelKind::kTask ||
                     model.kind == ast::ModelKind::kProcess;
    if (!net || !run->models.files[model.file_index].requested) continue;
    results.push_back(analysis.Analyze(model));
    auto own = options.process_thresholds.find(model.name);
    if (used.contains(&model) && own == options.process_thresholds.end()) continue;
    Gate gate;
    gate.min_success_probability = options.thresholds.min_success_probability;
    gate.max_expected_time = options.thresholds.max_expected_cycle_seconds;
    if (own != options.process_thresholds.end()) {
      if (own->second.min_success_probability) gate.min_success_probability = own->second.min_success_probability;
      if (own->second.max_expected_cycle_seconds) gate.max_expected_time = own->second.max_expected_cycle_seconds;
    }
    CheckGate(results.back(), gate, sink);
  }
  return results;
}

int RunAnalyzeCommand(const AnalyzeCommandOptions& options, std::ostream& out, std::ostream& err,
                      const DurationProvider& durations) {
  std::unique_ptr<CheckRun> run = RunCheck(options.check.check);
  for (const IoProblem& problem : run->io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  if (run->has_fatal_io_problem()) return 2;
  DiagnosticSink sink;
  std::optional<OutcomeStats> stats;
  if (!options.outcome_stats.empty()) {
    std::ifstream in(options.outcome_stats, std::ios::binary);
    if (!in) {
      err << "lightrocks: error: cannot read outcome statistics `" << options.outcome_stats << "`\n";
      return 2;
    }
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const FileId file = run->models.sources.Add(options.outcome_stats, std::move(text));
    stats = ParseOutcomeStats(run->models.sources, file, sink);
  }
  std::map<std::string, double> simulated;
  if (durations) {
    bool ok = true;
    simulated = durations(*run, sink, ok);
    if (!ok) return 2;
  }
  std::vector<NetProbabilities> results = RunProbabilityAnalysis(
      *run, options, stats ? &*stats : nullptr, durations ? &simulated : nullptr, sink);
  std::sort(results.begin(), results.end(), [](const NetProbabilities& a, const NetProbabilities& b) {
    return a.model->qualified_name < b.model->qualified_name;
  });
  // Statistics for paths that no analysed net has.
  if (stats) {
    for (const auto& [path, counts] : stats->by_path) {
      const std::string root = path.substr(0, path.find('/'));
      bool found = false;
      for (const NetProbabilities& r : results) {
        if (r.model->name != root) continue;
        // Walk the instance names down from the root.
        const ModelSymbol* model = r.model;
        std::size_t at = root.size();
        found = true;
        while (found && at < path.size()) {
          const std::size_t next = path.find('/', at + 1);
          const std::string name = path.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1);
          const auto* net = std::get_if<ast::Net>(&model->file->model);
          const ModelSymbol* child = nullptr;
          if (net != nullptr) {
            for (std::size_t n = 0; n < net->nodes.size(); ++n) {
              if (net->nodes[n].name.name == name) child = run->program->info(model).node_models[n];
            }
          }
          found = child != nullptr;
          model = child;
          at = next == std::string::npos ? path.size() : next;
        }
        found = found && model != nullptr && model->kind == ast::ModelKind::kAction;
        if (found) break;
      }
      if (!found && !counts.empty()) {
        Diagnostic& d = sink.Report(Code::LR504, counts.front().span,
                                    "`" + path + "` names no action instance of an analysed net");
        d.help = "a path is the analysed model's name, then instance names down to an action";
      }
    }
  }
  AdoptFindings(*run, sink.Take(), options.check.check);
  return EmitRun(*run, options.check, RenderText(results), out, err, RenderJson(results));
}

}  // namespace lr
