#include "sim/internal/single_run.h"

#include <algorithm>

namespace lr::sim {
namespace {

bool PathMatches(const std::vector<std::string>& wanted, const std::vector<std::string>& chain) {
  // `chain` runs from the root; the scenario may name the root or start below it.
  if (wanted.size() == chain.size()) return wanted == chain;
  if (wanted.size() + 1 == chain.size()) return std::equal(wanted.begin(), wanted.end(), chain.begin() + 1);
  return false;
}

}  // namespace

std::string JoinPath(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : "/") + name;
  return out;
}

std::optional<std::string> OutcomeChooser::Choose(const std::vector<std::string>& chain,
                                                  const std::string& path,
                                                  const std::vector<std::string>& possible,
                                                  const std::vector<WitnessStep>& witness) {
  if (scenario_ == nullptr) return possible.front();
  auto problem = [&](Span span, const std::string& message) {
    Diagnostic& d = sink_.Report(Code::LR614, span, message);
    d.witness = witness;
    return std::nullopt;
  };
  const auto& lines = scenario_->lines;
  if (line_ < lines.size() && PathMatches(lines[line_].path, chain)) {
    const ScenarioLine& wanted = lines[line_];
    if (std::find(possible.begin(), possible.end(), wanted.outcome) == possible.end()) {
      std::string listed;
      for (std::size_t i = 0; i < possible.size(); ++i) {
        listed += std::string(i == 0 ? "" : i + 1 == possible.size() ? " or " : ", ") + "`" +
                  possible[i] + "`";
      }
      return problem(wanted.outcome_span, "the scenario takes `" + wanted.outcome + "` at `" + path +
                                              "`, but on this path it can only finish with " + listed);
    }
    ++line_;
    return wanted.outcome;
  }
  if (possible.size() == 1) return possible.front();
  if (line_ >= lines.size()) {
    return problem(lines.empty() ? scenario_->file : lines.back().span,
                   "the scenario ends before the decision at `" + path + "` (" +
                       std::to_string(possible.size()) + " possible outcomes)");
  }
  return problem(lines[line_].span, "the scenario names `" + JoinPath(lines[line_].path) +
                                        "` next, but the next decision is at `" + path + "`");
}

void OutcomeChooser::Ended(const std::string& outcome, const std::vector<WitnessStep>& witness) {
  if (scenario_ == nullptr || line_ >= scenario_->lines.size()) return;
  Diagnostic& d = sink_.Report(Code::LR614, scenario_->lines[line_].span,
                               "the run ended with `" + outcome +
                                   "` before this line of the scenario was reached");
  d.witness = witness;
}

TraceStep StepOf(const Machine& machine, KinematicCell& cell, const State& state,
                 const Execution& execution, double time, bool with_clearance) {
  TraceStep step;
  step.chain = machine.ChainOf(state);
  step.action = step.chain.empty() ? std::string() : machine.chart().states[state.stack.back().state].model->name;
  step.call = execution.call;
  step.kind = execution.kind;
  step.duration = execution.duration;
  step.note = execution.note;
  step.time = time;
  step.joints_known = execution.robot.known;
  if (execution.robot.known) {
    step.q = execution.robot.q;
    step.tcp = cell.Tcp(execution.robot.q);
    if (with_clearance) step.clearance = cell.Clearance(execution.robot.q, execution.robot.objects);
  }
  if (execution.robot.objects.held >= 0) step.held = cell.object_names()[execution.robot.objects.held];
  return step;
}

}  // namespace lr::sim
