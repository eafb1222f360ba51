#include "sim/internal/machine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "frontend/printer.h"

namespace lr::sim {
namespace {

void Put(std::string& out, const void* data, std::size_t size) {
  out.append(static_cast<const char*>(data), size);
}
void PutInt(std::string& out, std::int64_t value) { Put(out, &value, sizeof value); }
void PutDouble(std::string& out, double value) { Put(out, &value, sizeof value); }
void PutString(std::string& out, const std::string& text) {
  PutInt(out, static_cast<std::int64_t>(text.size()));
  out += text;
}
void PutPlacement(std::string& out, const Placement& p) {
  for (double v : p.position) PutDouble(out, v);
  for (double v : p.rotation) PutDouble(out, v);
}

std::string Millimetres(double metres) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f mm", metres * 1000);
  return buffer;
}

// The dimension of a parameter type, to find the speed, distance and angle of a call.
bool HasDimension(const Type& type, Dimension dimension) {
  return type.kind == Type::Kind::kQuantity && type.dimension == dimension;
}

const Dimension kLength = Dimension::Of(1, 0, 0, 0);
const Dimension kAngle = Dimension::Of(0, 0, 0, 1);
const Dimension kVelocity = Dimension::Of(1, 0, -1, 0);

}  // namespace

void Encode(const State& state, std::string& out) {
  PutInt(out, static_cast<std::int64_t>(state.stack.size()));
  for (const Frame& frame : state.stack) {
    PutInt(out, frame.state);
    for (const Value& value : frame.params) {
      PutInt(out, static_cast<int>(value.kind));
      PutInt(out, value.boolean);
      PutDouble(out, value.number);
      PutString(out, value.text);
      PutInt(out, value.origin.file);
      PutInt(out, value.origin.begin);
    }
    PutInt(out, static_cast<std::int64_t>(frame.taken.size()));
    for (const auto& [transition, count] : frame.taken) {
      PutInt(out, transition);
      PutInt(out, count);
    }
  }
  const Robot& robot = state.robot;
  PutInt(out, robot.known);
  for (double v : robot.q) PutDouble(out, v);
  PutInt(out, robot.closed);
  PutInt(out, robot.grip_known);
  PutString(out, robot.at);
  for (const Placement& p : robot.objects.poses) PutPlacement(out, p);
  PutInt(out, robot.objects.held);
  PutPlacement(out, robot.objects.held_in_mount);
  for (const std::string& body : robot.objects.lifting_off) PutString(out, body);
}

Machine::Machine(const Program& program, const ModelSymbol& root, KinematicCell& cell,
                 DiagnosticSink& sink, const SimOptions& options, SimulationReport& report)
    : program_(program),
      root_(root),
      cell_(cell),
      sink_(sink),
      options_(options),
      report_(report),
      chart_(BuildStatechart(program, root)) {
  for (std::size_t t = 0; t < chart_.transitions.size(); ++t) {
    const StatechartTransition& transition = chart_.transitions[t];
    // The first of two transitions for one outcome wins (LR405 is reported by check).
    transition_of_.try_emplace({transition.source, transition.outcome}, static_cast<int>(t));
  }
}

std::vector<Value> Machine::Bind(const ModelInfo& target,
                                 const std::vector<StatechartBinding>& bindings,
                                 const ModelInfo* parent_info,
                                 const std::vector<Value>* parent_params) {
  std::vector<Value> params(target.params.size());
  const Scope parent{parent_info, parent_params, {}};
  for (std::size_t p = 0; p < target.params.size(); ++p) {
    const ParamInfo& param = target.params[p];
    const StatechartBinding* binding = p < bindings.size() ? &bindings[p] : nullptr;
    if (param.type.is_robot_api()) {
      const std::string device = cell_.DeviceOf(*param.type.interface);
      if (!device.empty()) params[p] = Value{Value::Kind::kDevice, false, 0, device, {}};
      continue;
    }
    if (binding != nullptr && binding->source == StatechartBinding::Source::kAssigned &&
        binding->value != nullptr) {
      params[p] = Evaluate(*binding->value, parent);
    } else if (binding != nullptr && binding->source == StatechartBinding::Source::kPropagated &&
               parent_info != nullptr && parent_params != nullptr) {
      for (std::size_t q = 0; q < parent_info->params.size() && q < parent_params->size(); ++q) {
        if (parent_info->params[q].decl->name.name == param.decl->name.name) {
          params[p] = (*parent_params)[q];
        }
      }
    } else if (param.decl->default_value) {
      // A default sees the parameters bound before it.
      params[p] = Evaluate(*param.decl->default_value, Scope{&target, &params, {}});
    }
  }
  return params;
}

std::optional<std::string> Machine::Enter(State& state, int target,
                                          const std::vector<StatechartBinding>& bindings,
                                          const ModelInfo* parent_info,
                                          const std::vector<Value>* parent_params) {
  int current = target;
  const std::vector<StatechartBinding>* current_bindings = &bindings;
  std::vector<Value> inherited = parent_params ? *parent_params : std::vector<Value>{};
  const ModelInfo* inherited_info = parent_info;
  while (true) {
    const StatechartState& s = chart_.states[current];
    if (s.kind == StatechartState::Kind::kFinal) return s.name;  // `start -> outcome`
    const ModelInfo& info = program_.info(s.model);
    Frame frame;
    frame.state = current;
    frame.params = Bind(info, *current_bindings, inherited_info,
                        inherited_info ? &inherited : nullptr);
    state.stack.push_back(std::move(frame));
    if (s.kind == StatechartState::Kind::kSimple) return std::nullopt;
    if (s.initial < 0) return std::string();  // no start transition (LR406)
    inherited = state.stack.back().params;
    inherited_info = &info;
    current_bindings = &s.initial_bindings;
    current = s.initial;
  }
}

std::optional<State> Machine::Start(PathEnd& end) {
  State state;
  const std::optional<Joints> home = cell_.home();
  state.robot.known = home.has_value();
  if (home) {
    state.robot.q = *home;
    state.robot.at = "home";
  }
  state.robot.objects = cell_.InitialLayout();
  start_q_ = home ? *home : Joints(cell_.dof(), 0.0);
  // A `home` that cannot be used is its finding at the workcell (LR601, LR610); the motions it
  // leaves unchecked are LR618's, which names it.
  if (cell_.PoseFailed("home")) report_.blocking_poses.insert("home");
  if (home) {
    const ClearanceResult clash = cell_.Clearance(*home, state.robot.objects);
    if (clash.in_collision) {
      // Every run starts here; motions from it are not checked on top of this finding.
      Diagnostic& d = sink_.Report(Code::LR602, cell_.PoseSpan("home"),
                                   "the robot starts every run at taught pose `home`, where `" +
                                       clash.body_a + "` collides with `" + clash.body_b + "`");
      d.help = "teach `home` where the robot is clear of the cell";
      report_.blocking_poses.insert("home");
      state.robot.known = false;
      state.robot.at.clear();
    }
  }
  if (root_.kind == ast::ModelKind::kAction) {
    Frame frame;
    frame.state = 0;
    frame.params = Bind(program_.info(&root_), {}, nullptr, nullptr);
    state.stack.push_back(std::move(frame));
    return state;
  }
  const std::optional<std::string> immediate = Enter(state, 0, {}, nullptr, nullptr);
  if (!immediate) return state;
  if (immediate->empty()) {
    end.kind = PathEnd::Kind::kStuck;
    return std::nullopt;
  }
  const int child = state.stack.back().state;
  state.stack.pop_back();
  Advance advance = Propagate(std::move(state), child, *immediate);
  if (advance.next) return std::move(advance.next);
  end = advance.end;
  return std::nullopt;
}

std::vector<std::string> Machine::ChainOf(const State& state) const {
  std::vector<std::string> chain;
  for (const Frame& frame : state.stack) chain.push_back(chart_.states[frame.state].name);
  return chain;
}

std::string Machine::PathOf(const State& state) const {
  std::string path;
  for (std::size_t f = 1; f < state.stack.size(); ++f) {
    if (!path.empty()) path += '/';
    path += chart_.states[state.stack[f].state].name;
  }
  return path.empty() ? chart_.states[state.stack.front().state].name : path;
}

Span Machine::SpanOf(const State& state) const {
  return chart_.states[state.stack.back().state].span;
}

std::string Machine::FromName(const Robot& robot) const {
  if (!robot.at.empty()) return "`" + robot.at + "`";
  return KinematicCell::Degrees(robot.q);
}

Diagnostic* Machine::Report(Code code, Span span, const std::string& message,
                            const std::vector<WitnessStep>& witness, const State& state) {
  std::string key = std::to_string(static_cast<int>(code)) + ':' + std::to_string(span.file) + ':' +
                    std::to_string(span.begin) + ':' + message;
  if (!reported_.insert(std::move(key)).second) return nullptr;
  Diagnostic& d = sink_.Report(code, span, message);
  d.witness = witness;
  d.witness.push_back({PathOf(state), SpanOf(state)});
  return &d;
}

Value Machine::Sensor(const Robot& robot, const CallSite& call, const Value& receiver,
                      const std::vector<Value>& args) const {
  if (receiver.kind != Value::Kind::kDevice) return Value::Unknown();
  const MethodSignature* signature = program_.FindSignature(call.method);
  if (signature == nullptr || signature->result.kind != Type::Kind::kBoolean) return Value::Unknown();
  const auto& params = signature->params;
  if (!cell_.tool_name().empty() && receiver.text == cell_.tool_name()) {
    // `holding()`: does the tool hold anything; `holds(part)`: false when it holds nothing,
    // unknown otherwise (the simulation does not know which part a domain value names).
    if (!robot.grip_known) return Value::Unknown();
    if (params.empty()) return Value::Bool(robot.objects.held >= 0);
    if (params.size() == 1 && params[0].kind == Type::Kind::kInterface &&
        !params[0].is_robot_api()) {
      return robot.objects.held >= 0 ? Value::Unknown() : Value::Bool(false);
    }
    return Value::Unknown();
  }
  if (receiver.text == cell_.robot_name() && params.size() == 1 &&
      params[0].kind == Type::Kind::kPose) {
    // `reached(target)`: is the TCP at the taught pose.
    if (!robot.known || args.empty() || args[0].kind != Value::Kind::kPose) return Value::Unknown();
    const std::optional<PoseId> pose = cell_.FindPose(args[0].text);
    if (!pose || !cell_.HasPose(*pose)) return Value::Unknown();
    return Value::Bool(cell_.AtPose(robot.q, *pose));
  }
  return Value::Unknown();
}

Execution Machine::Execute(const State& state, const std::vector<WitnessStep>& witness,
                           const std::vector<Value>* arguments) {
  const Frame& frame = state.stack.back();
  const StatechartState& node = chart_.states[frame.state];
  const ModelInfo& info = program_.info(node.model);
  const auto& action = std::get<ast::Action>(node.model->file->model);
  Execution execution;
  execution.robot = state.robot;
  execution.kind = "opaque";
  const Scope pure{&info, &frame.params, {}};
  auto scope_with_sensors = [&](const Robot& robot) {
    Scope scope{&info, &frame.params, {}};
    scope.sensor = [this, &robot](const CallSite& call, const Value& receiver,
                                  const std::vector<Value>& args) {
      return Sensor(robot, call, receiver, args);
    };
    return scope;
  };
  // Entry rules: a rule the state decides as false stops the run-time system.
  {
    const Scope scope = scope_with_sensors(state.robot);
    for (const ast::EntryRule& entry : action.entries) {
      if (!Evaluate(*entry.condition, scope).is_false()) continue;
      if (Diagnostic* d = Report(Code::LR612, entry.span,
                                 "the entry rule of `" + node.model->name +
                                     "` is false when `" + PathOf(state) +
                                     "` runs on this path, so the run-time system stops with "
                                     "\"precondition failed\"",
                                 witness, state)) {
        d->notes.push_back({"`" + node.name + "` runs here", node.span});
        d->help = "make the path reach `" + node.name +
                  "` only in a state where the rule holds, or relax the rule";
      }
      execution.stopped = true;
      return execution;
    }
  }
  // The robot API call.
  const CallSite* call = nullptr;
  for (const CallSite& site : info.execution_calls) {
    if (site.robot_api) {
      call = &site;
      break;
    }
  }
  bool empty_grasp = false;
  if (call != nullptr) {
    const auto& member = *call->call;
    execution.call = PrintExpr(*member.base) + "." + member.member.name;
    std::vector<Value> args;
    if (arguments != nullptr) {
      args = *arguments;
    } else {
      for (const auto& argument : member.arguments) args.push_back(Evaluate(*argument, pure));
    }
    const auto& stereotypes = call->method->stereotypes;
    Robot& robot = execution.robot;
    if (stereotypes.Has("ptp") || stereotypes.Has("lin") || stereotypes.Has("compliant")) {
      execution.kind = stereotypes.Has("ptp") ? "ptp" : stereotypes.Has("lin") ? "lin" : "compliant";
      Move(state, execution.kind, *call, args, witness, execution);
    } else if (stereotypes.Has("grasp")) {
      execution.kind = "grasp";
      robot.closed = true;
      if (!robot.known) {
        robot.grip_known = false;
      } else if (robot.objects.held < 0) {
        const int object = cell_.ObjectInGraspZone(robot.q, robot.objects);
        if (object >= 0) {
          robot.objects = cell_.Grasp(robot.q, object, robot.objects);
        } else {
          empty_grasp = cell_.has_grasp_zone();
        }
      }
    } else if (stereotypes.Has("release")) {
      execution.kind = "release";
      robot.closed = false;
      if (robot.known) robot.objects = cell_.Release(robot.q, robot.objects);
      robot.objects.held = -1;
      robot.grip_known = true;
    } else if (stereotypes.Has("sensor")) {
      execution.kind = "sensor";
    }
  }
  if (execution.kind != "ptp" && execution.kind != "lin" && action.duration) {
    const Value duration = Evaluate(*action.duration, pure);
    if (duration.kind == Value::Kind::kNumber) execution.duration = duration.number;
  }
  // Exits in source order: the first that holds is the outcome; unknown ones are branches.
  const Scope scope = scope_with_sensors(execution.robot);
  bool decided = false;
  for (const ast::ExitRule& exit : action.exits) {
    const Value value = Evaluate(*exit.condition, scope);
    if (value.is_false()) continue;
    execution.outcomes.push_back(exit.outcome.name);
    if (value.is_true()) {
      decided = true;
      break;
    }
  }
  if (empty_grasp && !decided) {
    if (Diagnostic* d = Report(
            Code::LR606, node.span,
            "`" + node.name + "` (action `" + node.model->name + "`) " +
                (cell_.suction() ? "sucks at " : "closes the gripper at ") +
                FromName(execution.robot) +
                (cell_.suction() ? ", where no object's surface is within 2 mm of the cup's TCP, and `"
                                 : ", where no object lies between the fingers, and `") +
                node.model->name + "` has no outcome for an empty grasp",
            witness, state)) {
      if (!execution.robot.at.empty() && cell_.HasPose(execution.robot.at)) {
        d->notes.push_back({"pose `" + execution.robot.at + "` is taught here",
                            cell_.PoseSpan(execution.robot.at)});
      }
      d->help = "teach the pose where the object is, or give `" + node.model->name +
                "` an exit for an empty grasp (one that is then true, such as `exit empty: "
                "!" + (cell_.tool_name().empty() ? std::string("gripper") : cell_.tool_name()) +
                ".holding();`) and handle it";
    }
    if (execution.outcomes.empty()) execution.stopped = true;
    return execution;
  }
  if (execution.outcomes.empty()) {
    if (Diagnostic* d = Report(Code::LR613, action.name.span,
                               "no exit condition of `" + node.model->name + "` holds when `" +
                                   PathOf(state) + "` runs on this path, so the run-time system "
                                   "stops with \"no exit condition held\"",
                               witness, state)) {
      d->notes.push_back({"`" + node.name + "` runs here", node.span});
      d->help = "add an exit for this situation, or change the path so that it does not arise";
    }
    execution.stopped = true;
  }
  return execution;
}

void Machine::Move(const State& state, const std::string& kind, const CallSite& call,
                   const std::vector<Value>& args, const std::vector<WitnessStep>& witness,
                   Execution& execution) {
  Robot& robot = execution.robot;
  const MethodSignature* signature = program_.FindSignature(call.method);
  if (signature == nullptr) return;
  const Value* pose = nullptr;
  const Value* length = nullptr;
  const Value* angle = nullptr;
  const Value* speed = nullptr;
  for (std::size_t a = 0; a < signature->params.size() && a < args.size(); ++a) {
    const Type& type = signature->params[a];
    if (type.kind == Type::Kind::kPose && pose == nullptr) pose = &args[a];
    if (HasDimension(type, kLength) && length == nullptr) length = &args[a];
    if (HasDimension(type, kAngle) && angle == nullptr) angle = &args[a];
    if ((HasDimension(type, kVelocity) || type.kind == Type::Kind::kDouble) && speed == nullptr) {
      speed = &args[a];
    }
  }
  const ObjectLayout layout = robot.objects;
  // A grasped object is lifted off what it rested on by the first motion after the grasp.
  robot.objects.lifting_off.clear();
  const std::string held = layout.held >= 0 ? cell_.object_names()[layout.held] : std::string();

  if (kind == "compliant") {
    if (!robot.known) {
      execution.note = "not checked: the configuration before it is not known";
      Unchecked(state, MotionKind::kCompliant, "relative", held, UncheckedReason::kStartUnknown);
      return;
    }
    const double translation = length && length->kind == Value::Kind::kNumber ? length->number : 0;
    const double rotation = angle && angle->kind == Value::Kind::kNumber ? angle->number : 0;
    // `<<compliant, axisX>>` names the TCP axis of the relative motion; z by default.
    const auto& stereotypes = call.method->stereotypes;
    const int axis = stereotypes.Has("axisX") ? 0 : stereotypes.Has("axisY") ? 1 : 2;
    std::string key = "compliant";
    for (double v : robot.q) PutDouble(key, v);
    PutDouble(key, translation);
    PutDouble(key, rotation);
    PutInt(key, axis);
    {
      State probe;
      probe.robot.objects = layout;
      Encode(probe, key);
    }
    auto cached = motions_.find(key);
    if (cached == motions_.end()) {
      const auto started = std::chrono::steady_clock::now();
      MotionResult result = cell_.Compliant(robot.q, translation, rotation, axis, layout);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      ++report_.motions_checked;
      report_.motion_seconds += seconds;
      MotionRow row;
      row.where = PathOf(state);
      row.from = robot.at.empty() ? "(joints)" : robot.at;
      row.to = "relative";
      row.kind = MotionKind::kCompliant;
      row.held = held;
      row.samples = result.samples;
      row.seconds_checked = seconds;
      if (result.verdict == MotionResult::Verdict::kCollides) {
        row.verdict = MotionVerdict::kCollides;
      } else if (result.stopped) {
        row.verdict = MotionVerdict::kStopped;
        row.stop_reason = result.stop_reason;
      }
      report_.motions.push_back(row);
      if (result.verdict == MotionResult::Verdict::kCollides) {
        char percent[16];
        std::snprintf(percent, sizeof percent, "%.0f%%", 100 * result.fraction);
        if (Diagnostic* d = Report(
                Code::LR603, SpanOf(state),
                "compliant motion of `" + chart_.states[state.stack.back().state].name + "` (" +
                    execution.call + ") from " + FromName(robot) + (held.empty() ? "" : " holding `" + held + "`") +
                    " touches at " + percent + " of its path: `" + result.body_a + "` with `" +
                    result.body_b + "`, a contact the workcell does not allow",
                witness, state)) {
          d->help = "if this contact is intended, add `contact " + result.body_a + " with " +
                    result.body_b + ";` to the workcell";
        }
      }
      cached = motions_.emplace(key, std::move(result)).first;
    }
    robot.q = cached->second.q_end;
    robot.at.clear();
    if (cached->second.stopped) execution.note = "stopped by " + cached->second.stop_reason;
    return;
  }

  // ptp and lin: to a taught pose.
  const MotionKind motion = kind == "ptp" ? MotionKind::kPtp : MotionKind::kLin;
  const std::optional<PoseId> target_id =
      pose != nullptr && pose->kind == Value::Kind::kPose ? cell_.FindPose(pose->text) : std::nullopt;
  if (target_id && cell_.PoseFailed(*target_id)) {
    // Taught, but not usable: its finding is at the workcell (LR601, LR610).
    execution.note = "not checked: the target pose cannot be used";
    Unchecked(state, motion, pose->text, held, UncheckedReason::kTargetUnusable);
    ++report_.motions_blocked;
    report_.blocking_poses.insert(pose->text);
    robot.known = false;
    robot.at.clear();
    return;
  }
  if (!target_id || !cell_.HasPose(*target_id)) {
    execution.note = "not checked: the target is not known on this path";
    Unchecked(state, motion, "?", held, UncheckedReason::kTargetUnknown);
    ++report_.targets_unknown;
    robot.known = false;
    robot.at.clear();
    return;
  }
  const std::string& target = pose->text;
  const PoseId target_pose = *target_id;
  const Span at = pose->origin.valid() ? pose->origin : SpanOf(state);
  if (!robot.known) {
    // The start is not known (no `home`, or an unknown target before): begin at the target.
    const KinematicCell::PoseSolution solution = cell_.Solve(target_pose, start_q_, layout);
    execution.note = "not checked: the configuration before it is not known";
    Unchecked(state, motion, target, held, UncheckedReason::kStartUnknown);
    // Not the first motion of a cell without `home` (LR611): an earlier motion was not checked.
    if (cell_.home() || cell_.PoseFailed("home")) ++report_.motions_blocked;
    robot.known = solution.reachable && solution.collision_free;
    robot.q = solution.q;
    robot.at = robot.known ? target : std::string();
    if (!cell_.home() && !cell_.PoseFailed("home") && solution.reachable) {
      Diagnostic* d = Report(Code::LR611, cell_.workcell().name.span,
                             "workcell `" + cell_.workcell().name.name +
                                 "` has no `home` pose, so the first motion (of `" +
                                 PathOf(state) + "` to `" + target + "`) was not checked",
                             witness, state);
      if (d != nullptr) d->help = "teach `pose home joints (…);` where the robot waits between cycles";
    }
    return;
  }
  const KinematicCell::PoseSolution solution = cell_.Solve(target_pose, robot.q, layout);
  if (solution.reachable && !solution.collision_free && !(layout == cell_.InitialLayout())) {
    // Collision-free when taught (or LR602 there), but not with what this path holds or has
    // moved: only the path shows it.
    const ClearanceResult clash = cell_.Clearance(solution.q, layout);
    if (clash.in_collision) {
      if (Diagnostic* d = Report(
              Code::LR602, at,
              "at taught pose `" + target + "`" + (held.empty() ? "" : ", holding `" + held + "`,") +
                  " `" + clash.body_a + "` collides with `" + clash.body_b + "` on this path",
              witness, state)) {
        d->notes.push_back({"`" + chart_.states[state.stack.back().state].name + "` moves here",
                            SpanOf(state)});
        d->notes.push_back({"pose `" + target + "` is taught here", cell_.PoseSpan(target_pose)});
        d->notes.push_back({"joints " + KinematicCell::Degrees(solution.q), Span{}});
        d->joints = solution.q;
      }
    }
  }
  if (!solution.reachable || !solution.collision_free) {
    // The pose itself is the root cause (LR601/LR602 at the pose): neither this motion nor the
    // next one, which would start in the collision, is checked.
    execution.note = "not checked: the target pose is " +
                     std::string(solution.reachable ? "in collision" : "unreachable");
    Unchecked(state, motion, target, held,
              solution.reachable ? UncheckedReason::kTargetInCollision
                                 : UncheckedReason::kTargetUnreachable);
    ++report_.motions_blocked;
    report_.blocking_poses.insert(target);
    robot.known = false;
    robot.at.clear();
    return;
  }
  std::string key = kind;
  for (double v : robot.q) PutDouble(key, v);
  PutString(key, target);
  for (double v : solution.q) PutDouble(key, v);
  {
    State probe;
    probe.robot.objects = layout;
    Encode(probe, key);
  }
  auto cached = motions_.find(key);
  bool fresh = false;
  if (cached == motions_.end()) {
    const auto started = std::chrono::steady_clock::now();
    MotionResult result = motion == MotionKind::kPtp ? cell_.Ptp(robot.q, solution.q, layout)
                                                     : cell_.Lin(robot.q, target_pose, layout);
    if (motion == MotionKind::kLin && result.verdict != MotionResult::Verdict::kFree) {
      result.q_end = solution.q;  // the run goes on from the target
    }
    ReportMotion(state, kind, target_pose, at, result, solution.q, layout, witness);
    fresh = true;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    ++report_.motions_checked;
    report_.motion_seconds += seconds;
    report_.motions.back().seconds_checked = seconds;
    cached = motions_.emplace(key, std::move(result)).first;
  }
  const MotionResult& result = cached->second;
  double duration = result.joint_time;
  if (speed != nullptr && speed->kind == Value::Kind::kNumber && speed->number > 0) {
    // A Cartesian speed bounds the TCP; a plain number scales the joint velocities.
    bool cartesian = false;
    for (std::size_t a = 0; a < signature->params.size() && a < args.size(); ++a) {
      if (&args[a] == speed) cartesian = HasDimension(signature->params[a], kVelocity);
    }
    duration = cartesian ? std::max(duration, result.tcp_length / speed->number)
                         : duration / std::min(1.0, speed->number);
  }
  execution.duration = duration;
  if (fresh) {
    report_.motions.back().duration = duration;
    CheckJointMargins(state, target_pose, result.q_end, at, witness);
  }
  robot.q = result.q_end;
  robot.at = target;
}

void Machine::CheckJointMargins(const State& state, PoseId target_pose, const Joints& q, Span at,
                                const std::vector<WitnessStep>& witness) {
  // The pose table checks the configuration solved from `home` in the initial layout; a path
  // that reaches the pose on another branch, or a linear motion that ends where IK along the
  // line ends, can sit nearer a limit: checked here, where the robot actually is. The table's
  // configuration is the cell's one solve of the pose from there.
  const std::string& target = cell_.PoseName(target_pose);
  const Joints from = cell_.home().value_or(start_q_);
  const Joints table_q = cell_.Solve(target_pose, from, cell_.InitialLayout()).q;
  // A joint the table's configuration already has near its limit is the table's finding.
  std::set<std::string> reported_by_table;
  for (const KinematicCell::TightJoint& tight : cell_.TightJoints(table_q)) {
    reported_by_table.insert(tight.joint);
  }
  for (const KinematicCell::TightJoint& tight : cell_.TightJoints(q)) {
    if (reported_by_table.contains(tight.joint)) continue;
    char buffer[240];
    std::snprintf(buffer, sizeof buffer,
                  "on this path `%s` reaches `%s` with joint `%s` %.1f° from its limit (%.0f°); "
                  "the margin is %.0f°",
                  chart_.states[state.stack.back().state].name.c_str(), target.c_str(),
                  tight.joint.c_str(), tight.margin * 180 / M_PI, tight.limit * 180 / M_PI,
                  cell_.options().joint_limit_margin * 180 / M_PI);
    if (Diagnostic* d = Report(Code::LR608, at, buffer, witness, state)) {
      d->notes.push_back({"joints " + KinematicCell::Degrees(q), Span{}});
      d->joints = q;
      d->notes.push_back({"pose `" + target + "` is taught here", cell_.PoseSpan(target_pose)});
    }
  }
}

void Machine::Unchecked(const State& state, MotionKind kind, const std::string& to,
                        const std::string& held, UncheckedReason why) {
  ++report_.motions_unknown;
  MotionRow row;
  row.where = PathOf(state);
  row.from = state.robot.at.empty() ? (state.robot.known ? "(joints)" : "?") : state.robot.at;
  row.to = to;
  row.kind = kind;
  row.held = held;
  row.verdict = MotionVerdict::kNotChecked;
  row.unchecked = why;
  const std::string key = row.where + '\n' + row.from + '\n' + row.to + '\n' + row.held + '\n' +
                          std::to_string(static_cast<int>(why));
  if (unchecked_.insert(key).second) report_.motions.push_back(std::move(row));
}

void Machine::ReportMotion(const State& state, const std::string& kind, PoseId to_pose, Span at,
                           const MotionResult& result, const Joints& q_target,
                           const ObjectLayout& layout, const std::vector<WitnessStep>& witness) {
  const std::string& to = cell_.PoseName(to_pose);
  const Robot& robot = state.robot;
  const std::string held = layout.held >= 0 ? cell_.object_names()[layout.held] : std::string();
  const StatechartState& node = chart_.states[state.stack.back().state];
  MotionRow row;
  row.where = PathOf(state);
  row.from = robot.at.empty() ? "(joints)" : robot.at;
  row.to = to;
  row.kind = kind == "ptp" ? MotionKind::kPtp : MotionKind::kLin;
  row.held = held;
  row.samples = result.samples;
  row.duration = result.joint_time;
  row.verdict = MotionVerdict::kOk;
  char percent[16];
  std::snprintf(percent, sizeof percent, "%.0f%%", 100 * result.fraction);
  const std::string motion = "motion of `" + node.name + "` (" + kind + ") from " +
                             FromName(robot) + " to `" + to + "`" +
                             (held.empty() ? "" : " holding `" + held + "`");
  auto add_notes = [&](Diagnostic& d) {
    d.notes.push_back({"`" + node.name + "` (action `" + node.model->name + "`) moves here",
                       node.span});
    d.notes.push_back({"pose `" + to + "` is taught here", cell_.PoseSpan(to_pose)});
  };
  if (result.verdict == MotionResult::Verdict::kCollides) {
    const auto detour = cell_.Detour(robot.q, q_target, layout);
    if (detour) {
      row.verdict = MotionVerdict::kDetourFound;
      if (Diagnostic* d = Report(Code::LR603, at,
                                 motion + " collides at " + percent + " of its path: `" +
                                     result.body_a + "` with `" + result.body_b + "`",
                                 witness, state)) {
        std::string via;
        for (const Joints& q : *detour) {
          via += (via.empty() ? "" : ", then ") + KinematicCell::Degrees(q);
        }
        d->help = "a collision-free route exists via " +
                  (via.empty() ? std::string("a different joint path") : "joints " + via) +
                  "; teach these as via poses and move through them";
        add_notes(*d);
        d->notes.push_back(
            {cell_.options().motions == MotionChecking::kCertified
                 ? std::string("the path was certified by conservative advancement on distances")
                 : "the path was checked every " + Millimetres(cell_.options().resolution) +
                       " of robot motion",
             Span{}});
      }
    } else {
      row.verdict = MotionVerdict::kNoPath;
      const std::string budget = "RRTConnect found none in " +
                                 std::to_string(cell_.options().plan_iterations) +
                                 " iterations (`--plan-iterations`)";
      if (Diagnostic* d = Report(Code::LR604, at,
                                 motion + " collides at " + percent + " of its path (`" +
                                     result.body_a + "` with `" + result.body_b +
                                     "`), and no collision-free path was found",
                                 witness, state)) {
        add_notes(*d);
        d->notes.push_back({budget, Span{}});
      }
    }
  } else if (result.verdict != MotionResult::Verdict::kFree) {
    row.verdict = result.verdict == MotionResult::Verdict::kSingular ? MotionVerdict::kSingular
                                                                     : MotionVerdict::kLeavesWorkspace;
    if (Diagnostic* d = Report(Code::LR605, at, "linear " + motion + ": " + result.detail,
                               witness, state)) {
      add_notes(*d);
      d->help = "make it a joint-space motion (`<<ptp>>`) or move the pose away from the "
                "singularity";
    }
  }
  report_.motions.push_back(row);
}

Advance Machine::Follow(const State& state, Robot robot, const std::string& outcome) {
  State next = state;
  next.robot = std::move(robot);
  const int child = next.stack.back().state;
  next.stack.pop_back();
  return Propagate(std::move(next), child, outcome);
}

Advance Machine::Propagate(State next, int child, std::string current) {
  Advance advance;
  while (true) {
    if (next.stack.empty()) {
      advance.end = {PathEnd::Kind::kOutcome, current};
      return advance;
    }
    auto found = transition_of_.find({child, current});
    if (found == transition_of_.end()) {
      advance.end = {PathEnd::Kind::kStuck, current};  // LR404, reported by check
      return advance;
    }
    const int t = found->second;
    Frame& frame = next.stack.back();
    auto count = std::lower_bound(frame.taken.begin(), frame.taken.end(), std::make_pair(t, std::uint8_t{0}),
                                  [](const auto& a, const auto& b) { return a.first < b.first; });
    if (count == frame.taken.end() || count->first != t) count = frame.taken.insert(count, {t, 0});
    // Every transition of a cycle is taken once per time round it: K times round at most.
    if (count->second >= options_.max_cycles) {
      advance.end = {PathEnd::Kind::kCut, {}};
      return advance;
    }
    ++count->second;
    const StatechartTransition& transition = chart_.transitions[t];
    const StatechartState& target = chart_.states[transition.target];
    if (target.kind == StatechartState::Kind::kFinal) {
      current = target.name;
      child = frame.state;
      next.stack.pop_back();
      continue;
    }
    const ModelInfo& parent_info = program_.info(chart_.states[frame.state].model);
    const std::vector<Value> parent_params = frame.params;
    const std::optional<std::string> immediate =
        Enter(next, transition.target, transition.bindings, &parent_info, &parent_params);
    if (!immediate) {
      advance.next = std::move(next);
      return advance;
    }
    if (immediate->empty()) {
      advance.end = {PathEnd::Kind::kStuck, {}};
      return advance;
    }
    // A net whose start goes straight to an outcome finishes at once.
    child = next.stack.back().state;
    next.stack.pop_back();
    current = *immediate;
  }
}

}  // namespace lr::sim
