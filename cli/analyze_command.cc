// `lightrocks analyze`: outcome probabilities, expected cycle time and expected action runs of
// every requested net (docs/probability.md), with the gates LR502 and LR503.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>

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

int RunAnalyzeCommand(const AnalyzeCommandOptions& options, std::ostream& out, std::ostream& err,
                      const DurationSource& durations) {
  AnalyzeOptions analyze;
  analyze.check = options.check.check;
  analyze.outcome_stats = options.outcome_stats;
  analyze.goals = options.goals;
  AnalyzeResult result = RunAnalysis(analyze, durations);
  for (const IoProblem& problem : result.run->io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  if (result.problem == AnalyzeProblem::kIo) return 2;
  if (!result.ok()) {
    err << "lightrocks: error: " << result.problem_message << "\n";
    return 2;
  }
  return EmitRun(*result.run, options.check, RenderText(result.nets), out, err,
                 RenderJson(result.nets));
}

}  // namespace lr
