#include "sim/simulated_robot.h"

#include <algorithm>

#include "sim/internal/machine.h"
#include "sim/internal/readings.h"
#include "sim/internal/single_run.h"

namespace lr {

using sim::Execution;
using sim::Readings;
using sim::State;
using sim::Value;

namespace {

std::vector<std::string> Strings(const std::vector<std::string_view>& chain) {
  return {chain.begin(), chain.end()};
}

std::string Join(const std::vector<std::string>& parts) {
  const std::string path = sim::JoinPath(parts);
  return path.empty() ? "(root)" : path;
}

Value FromRuntime(const lightrocks::Value& value) {
  using Kind = lightrocks::Value::Kind;
  switch (value.kind) {
    case Kind::kBoolean: return Value::Bool(value.boolean);
    case Kind::kInteger: return Value::Number(static_cast<double>(value.integer));
    case Kind::kNumber: return Value::Number(value.number);
    case Kind::kString: return Value{Value::Kind::kString, false, 0, value.text, {}};
    case Kind::kPose: return Value{Value::Kind::kPose, false, 0, value.text, {}};
    // The simulation does not know which workpiece a domain value names (sim/machine.cc).
    case Kind::kObject:
    case Kind::kNone: return Value::Unknown();
  }
  return Value::Unknown();
}

lightrocks::Value ToRuntime(const Value& value) {
  switch (value.kind) {
    case Value::Kind::kBool: return lightrocks::Value::Of(value.boolean);
    case Value::Kind::kNumber: return lightrocks::Value::Of(value.number);
    case Value::Kind::kString: return lightrocks::Value::Of(value.text);
    case Value::Kind::kPose: return lightrocks::Value::Of(lightrocks::Pose{value.text});
    default: return {};
  }
}

}  // namespace

struct SimulatedRobot::Impl {
  Impl(const Program& p, const ModelSymbol& root, KinematicCell& c, DiagnosticSink& s, const SimOptions& o)
      : program(p),
        cell(c),
        sink(s),
        options(o),
        machine(p, root, c, s, options, report),
        chooser(o.mode == SimOptions::Mode::kScenario ? o.scenario : nullptr, s) {
    report.root = root.name;
    PathEnd end;
    state = machine.Start(end);
    if (!state) End(end);
  }

  enum class Phase { kBetween, kEntry, kCall, kDecide };

  const ast::Action& RunningAction() const {
    return std::get<ast::Action>(machine.chart().states[state->stack.back().state].model->file->model);
  }
  const ModelInfo& RunningInfo() const {
    return program.info(machine.chart().states[state->stack.back().state].model);
  }
  sim::Scope SensorScope(const sim::Robot& robot) const {
    const sim::Frame& frame = state->stack.back();
    sim::Scope scope{&RunningInfo(), &frame.params, {}};
    scope.sensor = [this, &robot](const CallSite& call, const Value& receiver, const std::vector<Value>& args) {
      return machine.Sensor(robot, call, receiver, args);
    };
    return scope;
  }
  // The action's robot API call, as the interpreter makes it (the first in its execution).
  const CallSite* ExecutionCall() const {
    for (const CallSite& site : RunningInfo().execution_calls) {
      if (site.robot_api) return &site;
    }
    return nullptr;
  }
  std::string DeviceOfCall(const CallSite& site) const {
    const sim::Frame& frame = state->stack.back();
    const Value receiver = sim::Evaluate(*site.call->base, sim::Scope{&RunningInfo(), &frame.params, {}});
    return receiver.kind == Value::Kind::kDevice ? receiver.text : std::string();
  }

  void Diverge(std::string what) { divergences.push_back(std::move(what)); }

  void BeginAction() {
    phase = Phase::kEntry;
    execution.reset();
    chosen.clear();
    sim::ReadingGoal goal;
    for (const ast::EntryRule& entry : RunningAction().entries) goal.hold.push_back(entry.condition.get());
    if (std::optional<Readings> found = sim::RealiseReadings(goal, SensorScope(state->robot), program)) {
      readings = std::move(*found);
      return;
    }
    // An entry rule the state decides as false: the interpreter stops here (LR612), and so does
    // the program, reading the decided sensors.
    readings.clear();
    Execute(nullptr);
  }

  void Execute(const std::vector<Value>* arguments) {
    ++report.steps;
    execution = machine.Execute(*state, witness, arguments);
    const std::string path = machine.PathOf(*state);
    auto& measured = report.action_durations[path];
    measured.first += execution->duration;
    ++measured.second;
    time += execution->duration;
    step = sim::StepOf(machine, cell, *state, *execution, time, options.trace);
    std::optional<std::string> choice =
        execution->stopped ? std::nullopt : chooser.Choose(step.chain, path, execution->outcomes, witness);
    if (!choice) {
      // The run-time system stops here. The state stays for the sensors the program reads on
      // its way to stopping too (`stopped`).
      if (options.trace) report.trace.push_back(step);
      report.end = PathEnd{PathEnd::Kind::kStopped, {}};
      stopped = true;
      return;
    }
    chosen = *choice;
    // Readings under which the exits before the chosen one are false and the chosen one true.
    sim::ReadingGoal goal;
    for (const ast::ExitRule& exit : RunningAction().exits) {
      if (exit.outcome.name == chosen) {
        goal.first_true = exit.condition.get();
        break;
      }
      goal.fail.push_back(exit.condition.get());
    }
    if (std::optional<Readings> found = sim::RealiseReadings(goal, SensorScope(execution->robot), program)) {
      readings = std::move(*found);
    } else {
      readings.clear();
      Diverge("no sensor readings make `" + path + "` finish with `" + chosen + "`");
    }
  }

  void End(const PathEnd& end) {
    report.end = end;
    if (end.kind == PathEnd::Kind::kOutcome) {
      report.paths = 1;
      report.min_cycle = report.max_cycle = time;
      report.outcomes.push_back(end.outcome);
      chooser.Ended(end.outcome, witness);
    }
    state.reset();
    phase = Phase::kBetween;
  }

  // A sensor the program reads in its rules: the realised reading, else what the state decides.
  lightrocks::Value Read(const std::string& key, std::string_view method, const std::vector<Value>& args,
                         const std::string& device) {
    if (auto it = readings.find(key); it != readings.end()) return ToRuntime(it->second);
    const sim::Robot& robot = execution ? execution->robot : state->robot;
    for (const CallSite& site : RunningInfo().rule_calls) {
      if (site.method->name.name != method) continue;
      const Value decided = machine.Sensor(robot, site, Value{Value::Kind::kDevice, false, 0, device, {}}, args);
      if (decided.known()) return ToRuntime(decided);
    }
    Diverge("`" + machine.PathOf(*state) + "` reads " + key + ", which its rules do not read here");
    return {};
  }

  const Program& program;
  KinematicCell& cell;
  DiagnosticSink& sink;
  SimOptions options;
  SimulationReport report;
  sim::Machine machine;
  sim::OutcomeChooser chooser;
  std::optional<State> state;  // the running action; empty once the run ended
  Phase phase = Phase::kBetween;
  std::optional<Execution> execution;
  TraceStep step;
  std::string chosen;
  Readings readings;
  std::vector<WitnessStep> witness;
  bool stopped = false;        // the run-time system stopped at the action in `state`
  double time = 0;
  std::vector<std::string> divergences;
};

SimulatedRobot::SimulatedRobot(const Program& program, const ModelSymbol& root, KinematicCell& cell,
                               DiagnosticSink& sink, const SimOptions& options)
    : impl_(std::make_unique<Impl>(program, root, cell, sink, options)) {}

SimulatedRobot::~SimulatedRobot() = default;

void SimulatedRobot::Started(const std::vector<std::string_view>& chain) {
  Impl& s = *impl_;
  const std::vector<std::string> names = Strings(chain);
  if (!s.state || s.stopped) {
    s.Diverge("`" + Join(names) + "` starts after the run ended");
    return;
  }
  const std::vector<std::string> running = s.machine.ChainOf(*s.state);
  if (names == running) {
    s.BeginAction();
  } else if (names.size() >= running.size() || !std::equal(names.begin(), names.end(), running.begin())) {
    s.Diverge("the program starts `" + Join(names) + "` where the statechart runs `" + Join(running) + "`");
  }
  // Otherwise a net on the way to the running action starts.
}

void SimulatedRobot::Executing(const std::vector<std::string_view>& /*chain*/) {
  Impl& s = *impl_;
  if (s.state && !s.stopped && s.phase == Impl::Phase::kEntry) s.phase = Impl::Phase::kCall;
}

void SimulatedRobot::Deciding(const std::vector<std::string_view>& /*chain*/) {
  Impl& s = *impl_;
  if (!s.state || s.stopped || s.phase == Impl::Phase::kBetween) return;
  if (!s.execution) {
    if (const CallSite* call = s.ExecutionCall()) {
      s.Diverge("`" + s.machine.PathOf(*s.state) + "` decides without calling `" + call->method->name.name + "`");
    }
    s.Execute(nullptr);
  }
  if (!s.stopped) s.phase = Impl::Phase::kDecide;
}

void SimulatedRobot::Finished(const std::vector<std::string_view>& chain, std::string_view outcome) {
  Impl& s = *impl_;
  const std::vector<std::string> names = Strings(chain);
  if (!s.state) return;
  if (s.stopped) {
    if (names == s.machine.ChainOf(*s.state)) {
      s.Diverge("`" + Join(names) + "` finishes with `" + std::string(outcome) +
                "` where the run-time system stops");
    }
    return;
  }
  if (names != s.machine.ChainOf(*s.state)) return;  // a net finishing; the next start tells
  if (!s.execution) {
    s.Diverge("`" + Join(names) + "` finishes without executing");
    return;
  }
  if (std::string(outcome) != s.chosen) {
    s.Diverge("`" + Join(names) + "` finishes with `" + std::string(outcome) + "`, the run takes `" + s.chosen + "`");
  }
  s.step.outcome = std::string(outcome);
  if (s.options.trace) s.report.trace.push_back(s.step);
  const std::string path = s.machine.PathOf(*s.state);
  s.witness.push_back({path + ":" + s.step.outcome, s.machine.SpanOf(*s.state)});
  sim::Advance advance = s.machine.Follow(*s.state, s.execution->robot, s.step.outcome);
  s.phase = Impl::Phase::kBetween;
  if (advance.next) {
    s.state = std::move(advance.next);
  } else {
    s.End(advance.end);
  }
}

lightrocks::Value SimulatedRobot::Call(std::string_view interface, std::string_view method,
                                       const std::vector<lightrocks::Value>& arguments) {
  Impl& s = *impl_;
  const InterfaceSymbol* symbol = s.program.symbols().FindInterface(interface);
  const std::string device = symbol != nullptr ? s.cell.DeviceOf(*symbol) : std::string();
  std::vector<Value> args;
  for (const lightrocks::Value& argument : arguments) args.push_back(FromRuntime(argument));
  const std::string key = sim::ReadingKey(device, std::string(method), args);
  if (!s.state || s.phase == Impl::Phase::kBetween) {
    s.Diverge("the program calls " + key + " outside a running action");
    return {};
  }
  if (s.stopped) return s.Read(key, method, args, device);
  if (s.phase == Impl::Phase::kCall) {
    const CallSite* call = s.ExecutionCall();
    if (s.execution || call == nullptr) return {};  // further calls: the interpreter makes one
    if (call->method->name.name != method || s.DeviceOfCall(*call) != device) {
      s.Diverge("`" + s.machine.PathOf(*s.state) + "` calls " + key + " where its action calls `" +
                call->method->name.name + "`");
      return {};
    }
    s.Execute(&args);
    return {};
  }
  return s.Read(key, method, args, device);
}

const SimulationReport& SimulatedRobot::report() const { return impl_->report; }
const std::vector<std::string>& SimulatedRobot::divergences() const { return impl_->divergences; }

}  // namespace lr
