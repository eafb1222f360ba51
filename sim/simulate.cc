// Exploration strategies over the machine: exhaustive (depth first, identical states merged,
// cycle time folded bottom-up), and single runs (scenario or first outcome) with a trace.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "analysis/net_analysis.h"
#include "sim/internal/machine.h"
#include "sim/internal/single_run.h"
#include "sim/simulation.h"

namespace lr {
namespace {

using sim::Advance;
using sim::Execution;
using sim::Machine;
using sim::State;

// What is known about every path from one state to its end.
struct Summary {
  std::uint64_t paths = 0, cut = 0, stopped = 0;
  double min_time = std::numeric_limits<double>::infinity();
  double max_time = -std::numeric_limits<double>::infinity();
  std::uint64_t outcomes = 0;  // bit per root outcome (the first 64)
};

std::uint64_t Saturating(std::uint64_t a, std::uint64_t b) {
  return a > std::numeric_limits<std::uint64_t>::max() - b ? std::numeric_limits<std::uint64_t>::max()
                                                           : a + b;
}

constexpr std::size_t kMaxPathLength = 100'000;

class Explorer {
 public:
  Explorer(Machine& machine, const SimOptions& options, SimulationReport& report,
           std::vector<std::string> root_outcomes)
      : machine_(machine), options_(options), report_(report), root_outcomes_(std::move(root_outcomes)) {}

  Summary Explore(const State& state) {
    std::string key;
    if (!options_.record_paths) {
      sim::Encode(state, key);
      if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    }
    Summary summary;
    if (memo_.size() >= options_.max_states || witness_.size() >= kMaxPathLength) {
      report_.complete = false;
      summary.cut = 1;
      return summary;
    }
    ++report_.steps;
    const Execution execution = machine_.Execute(state, witness_);
    auto& measured = report_.action_durations[machine_.PathOf(state)];
    measured.first += execution.duration;
    ++measured.second;
    if (execution.stopped) {
      summary.stopped = 1;
      if (options_.record_paths) Record(PathEnd{PathEnd::Kind::kStopped, {}});
    }
    for (const std::string& outcome : execution.outcomes) {
      if (execution.stopped) break;
      witness_.push_back({machine_.PathOf(state) + ":" + outcome, machine_.SpanOf(state)});
      time_ += execution.duration;
      Advance advance = machine_.Follow(state, execution.robot, outcome);
      Summary sub;
      if (advance.next) {
        sub = Explore(*advance.next);
      } else if (advance.end.kind == PathEnd::Kind::kOutcome) {
        sub.paths = 1;
        sub.min_time = sub.max_time = 0;
        sub.outcomes = OutcomeBit(advance.end.outcome);
        if (options_.record_paths) Record(advance.end);
      } else {
        (advance.end.kind == PathEnd::Kind::kCut ? sub.cut : sub.stopped) = 1;
        if (options_.record_paths) Record(advance.end);
      }
      time_ -= execution.duration;
      witness_.pop_back();
      summary.paths = Saturating(summary.paths, sub.paths);
      summary.cut = Saturating(summary.cut, sub.cut);
      summary.stopped = Saturating(summary.stopped, sub.stopped);
      summary.outcomes |= sub.outcomes;
      if (sub.paths > 0) {
        summary.min_time = std::min(summary.min_time, execution.duration + sub.min_time);
        summary.max_time = std::max(summary.max_time, execution.duration + sub.max_time);
      }
    }
    if (!options_.record_paths) memo_.emplace(std::move(key), summary);
    return summary;
  }

  std::uint64_t OutcomeBit(const std::string& outcome) const {
    for (std::size_t o = 0; o < root_outcomes_.size() && o < 64; ++o) {
      if (root_outcomes_[o] == outcome) return std::uint64_t{1} << o;
    }
    return 0;
  }

  std::size_t states() const { return memo_.size(); }

 private:
  void Record(const PathEnd& end) {
    ExploredPath path;
    for (const WitnessStep& step : witness_) path.steps.push_back(step.label);
    path.end = end;
    path.time = time_;
    report_.explored.push_back(std::move(path));
  }

  Machine& machine_;
  const SimOptions& options_;
  SimulationReport& report_;
  std::vector<std::string> root_outcomes_;
  std::unordered_map<std::string, Summary> memo_;
  std::vector<WitnessStep> witness_;
  double time_ = 0;
};

// A single run: the scenario's outcomes, elsewhere the decided or first possible one.
void RunOnce(Machine& machine, KinematicCell& cell, State state, const SimOptions& options,
             DiagnosticSink& sink, SimulationReport& report) {
  std::vector<WitnessStep> witness;
  sim::OutcomeChooser chooser(options.mode == SimOptions::Mode::kScenario ? options.scenario : nullptr, sink);
  double time = 0;
  while (true) {
    if (witness.size() >= kMaxPathLength) {
      report.end = {PathEnd::Kind::kCut, {}};
      report.complete = false;
      return;
    }
    ++report.steps;
    const Execution execution = machine.Execute(state, witness);
    const std::string path = machine.PathOf(state);
    auto& measured = report.action_durations[path];
    measured.first += execution.duration;
    ++measured.second;
    time += execution.duration;
    TraceStep step = sim::StepOf(machine, cell, state, execution, time, options.trace);
    const std::optional<std::string> chosen =
        execution.stopped ? std::nullopt : chooser.Choose(step.chain, path, execution.outcomes, witness);
    if (!chosen) {
      if (options.trace) report.trace.push_back(std::move(step));
      report.end = {PathEnd::Kind::kStopped, {}};
      return;
    }
    step.outcome = *chosen;
    if (options.trace) report.trace.push_back(std::move(step));
    witness.push_back({path + ":" + *chosen, machine.SpanOf(state)});
    Advance advance = machine.Follow(state, execution.robot, *chosen);
    if (!advance.next) {
      report.end = advance.end;
      if (advance.end.kind == PathEnd::Kind::kOutcome) {
        report.paths = 1;
        report.min_cycle = report.max_cycle = time;
        report.outcomes.push_back(advance.end.outcome);
        chooser.Ended(advance.end.outcome, witness);
      }
      return;
    }
    state = std::move(*advance.next);
  }
}

void ReportUnreachedOutcomes(const Program& program, const ModelSymbol& root,
                             const KinematicCell& cell, const SimulationReport& report,
                             DiagnosticSink& sink) {
  const auto* net = std::get_if<ast::Net>(&root.file->model);
  if (net == nullptr) return;
  std::vector<std::string> unreached;
  for (const ast::Identifier& outcome : net->outcomes) {
    if (std::find(report.outcomes.begin(), report.outcomes.end(), outcome.name) == report.outcomes.end()) {
      unreached.push_back(outcome.name);
    }
  }
  if (unreached.empty()) return;
  // Outcomes the net analysis already finds unreachable are its findings (LR401 there).
  DiagnosticSink scratch;
  const NetAnalysis analysis = AnalyzeNets(program, scratch);
  const OutcomeSummary& summary =
      analysis.summaries[static_cast<std::size_t>(&program.info(&root) - program.infos().data())];
  for (const ast::Identifier& outcome : net->outcomes) {
    if (std::find(unreached.begin(), unreached.end(), outcome.name) == unreached.end()) continue;
    if (std::find(summary.outcomes.begin(), summary.outcomes.end(), outcome.name) ==
        summary.outcomes.end()) {
      continue;
    }
    Diagnostic& d = sink.Report(Code::LR401, outcome.span,
                                "no simulated path of `" + root.name + "` in workcell `" +
                                    cell.workcell().name.name + "` reaches outcome `" +
                                    outcome.name + "`");
    d.notes.push_back({"every branch was explored; what the robot holds and where it is rules "
                       "the outcome out on each path",
                       Span{}});
    d.help = "simulate a run that should reach it (`lightrocks simulate --scenario`) to see "
             "where it goes instead";
  }
}

}  // namespace

namespace {

SimulationReport SimulateOnce(const Program& program, const ModelSymbol& root, KinematicCell& cell,
                              DiagnosticSink& sink, const SimOptions& options);

}  // namespace

SimulationReport Simulate(const Program& program, const ModelSymbol& root, KinematicCell& cell,
                          DiagnosticSink& sink, const SimOptions& options) {
  if (cell.usable() && cell.jobs() > 1) {
    // The checks of PTP motions and the detour searches of colliding motions are independent
    // of each other and steer no path (a PTP ends at its target whatever it meets; a detour
    // only words the finding): a first run, its findings thrown away, notes them; they run
    // over the threads; the run that counts then finds every answer where it asks, as one
    // thread would have found it. Its other checks and IK come from the first run's
    // (KinematicCell keeps each answer).
    DiagnosticSink scratch(sink.error_limit());
    {
      // Checks are made again however the first run ends.
      struct Deferring {
        KinematicCell& cell;
        ~Deferring() { cell.DeferChecks(false); }
      } deferring{cell};
      cell.DeferChecks(true);
      SimulateOnce(program, root, cell, scratch, options);
    }
    cell.RunDeferredChecks();
  }
  return SimulateOnce(program, root, cell, sink, options);
}

namespace {

SimulationReport SimulateOnce(const Program& program, const ModelSymbol& root, KinematicCell& cell,
                              DiagnosticSink& sink, const SimOptions& options) {
  SimulationReport report;
  report.root = root.name;
  if (!cell.usable()) return report;
  Machine machine(program, root, cell, sink, options, report);
  PathEnd end;
  std::optional<State> start = machine.Start(end);
  const std::vector<std::string>& root_outcomes = program.info(&root).outcomes;
  if (!start) {
    report.end = end;
    if (end.kind == PathEnd::Kind::kOutcome) {
      report.paths = 1;
      report.min_cycle = report.max_cycle = 0;
      report.outcomes.push_back(end.outcome);
    }
    return report;
  }
  if (options.mode != SimOptions::Mode::kExhaustive) {
    RunOnce(machine, cell, std::move(*start), options, sink, report);
    return report;
  }
  Explorer explorer(machine, options, report, root_outcomes);
  const Summary summary = explorer.Explore(*start);
  report.states = options.record_paths ? report.steps : explorer.states();
  report.paths = summary.paths;
  report.cut_paths = summary.cut;
  report.stopped_paths = summary.stopped;
  if (summary.paths > 0) {
    report.min_cycle = summary.min_time;
    report.max_cycle = summary.max_time;
  }
  for (std::size_t o = 0; o < root_outcomes.size() && o < 64; ++o) {
    if (summary.outcomes & (std::uint64_t{1} << o)) report.outcomes.push_back(root_outcomes[o]);
  }
  if (report.targets_unknown > 0) {
    Diagnostic& d = sink.Report(Code::LR616, root.file->model_name()->span,
                                "`" + root.name + "` leaves the targets of its motions to the model "
                                "that uses it: " + std::to_string(report.motions_unknown) +
                                (report.motions_unknown == 1 ? " motion run" : " motion runs") +
                                " on its simulated paths were not checked");
    d.help = "verify the process or task that assigns the poses (give it on the command line "
             "with this model)";
  }
  if (report.motions_blocked > 0) {
    // The poses are findings of their own (LR601, LR602); this says what they kept from being
    // checked, so that turning those codes off never hides it and `--werror` can demand that
    // every motion was checked.
    std::string poses;
    for (const std::string& pose : report.blocking_poses) {
      poses += (poses.empty() ? "`" : ", `") + pose + "`";
    }
    const bool several = report.blocking_poses.size() > 1;
    Diagnostic& d = sink.Report(
        Code::LR618, root.file->model_name()->span,
        "on the simulated paths of `" + root.name + "`, " + std::to_string(report.motions_blocked) +
            (report.motions_blocked == 1 ? " motion run was" : " motion runs were") +
            " not checked: " + (poses.empty() ? std::string("they start where an unchecked motion ends")
                                              : std::string(several ? "their target poses " : "their target pose ") +
                                                    poses + (several ? " are" : " is") +
                                                    " unreachable or in collision (or the robot "
                                                    "starts there), and the motions after them "
                                                    "start there"));
    d.help = "fix the poses; the motions to and from them are then checked";
  }
  // Every path explored, none cut and none stopped (those have their own findings): a declared
  // outcome no path reaches is unreachable in this workcell, whatever the net analysis says from
  // the outcomes alone.
  if (report.complete && report.cut_paths == 0 && report.stopped_paths == 0 &&
      report.targets_unknown == 0) {
    ReportUnreachedOutcomes(program, root, cell, report, sink);
  }
  if (!report.complete) {
    Diagnostic& d = sink.Report(Code::LR615, root.file->model_name()->span,
                                "the exploration of `" + root.name + "` stopped after " +
                                    std::to_string(report.states) +
                                    " states; paths beyond were not verified");
    // What to split depends on what was simulated: a process into its tasks, a task into its
    // skills; a skill's retries end with each run of it, so there only K is left to lower.
    switch (root.kind) {
      case ast::ModelKind::kProcess:
        d.help = "lower `--max-cycles`, or verify the tasks of this process one by one";
        break;
      case ast::ModelKind::kTask:
        d.help = "lower `--max-cycles`, verify the skills of this task one by one, or move a retry "
                 "loop into the skill that retries (its counters end with each run of the skill)";
        break;
      default:
        d.help = "lower `--max-cycles`";
        break;
    }
  }
  return report;
}

}  // namespace

std::vector<const ModelSymbol*> SimulationRoots(const Program& program,
                                                const std::vector<bool>& requested) {
  auto is_requested = [&](const ModelSymbol& model) {
    const FileId id = program.models().files[model.file_index].id;
    return id < requested.size() && requested[id];
  };
  std::set<const ModelSymbol*> used;
  for (const ModelSymbol& model : program.symbols().models()) {
    if (!is_requested(model)) continue;
    for (const ModelSymbol* node : program.info(&model).node_models) {
      if (node != nullptr && node != &model) used.insert(node);
    }
  }
  std::vector<const ModelSymbol*> roots;
  for (const ModelSymbol& model : program.symbols().models()) {
    const bool net = model.kind == ast::ModelKind::kSkill || model.kind == ast::ModelKind::kTask ||
                     model.kind == ast::ModelKind::kProcess;
    if (net && is_requested(model) && !used.contains(&model)) roots.push_back(&model);
  }
  std::sort(roots.begin(), roots.end(), [](const ModelSymbol* a, const ModelSymbol* b) {
    return a->qualified_name < b->qualified_name;
  });
  return roots;
}

}  // namespace lr
