// The verify driver: pose checks, motion checks inside skills, bindings.
#include "verification/verify.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "verification/internal/motion.h"
#include "verification/internal/workcell_world.h"

namespace lr {
namespace {

using verification::Cell;
using verification::MotionCheck;
using verification::TaughtPose;

std::string Degrees(const Eigen::VectorXd& q) {
  std::string out = "(";
  char buffer[32];
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    std::snprintf(buffer, sizeof buffer, "%s%.1f", j ? ", " : "", q[j] * 180 / M_PI);
    out += buffer;
  }
  return out + ") deg";
}

std::string Meters(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f mm", value * 1000);
  return buffer;
}

// Where a motion action goes: the taught pose given to its motion call's `Pose` argument.
struct MotionTarget {
  std::string kind;  // "ptp", "lin"
  std::string pose;  // empty: not known statically (propagated from the enclosing net)
  Span span;         // the `@pose` expression
};

std::optional<MotionTarget> TargetOf(const Program& program, const ModelSymbol& action,
                                     const ast::Transition* incoming) {
  const ModelInfo& info = program.info(&action);
  for (const CallSite& call : info.execution_calls) {
    if (!call.robot_api) continue;
    std::string kind;
    if (call.method->stereotypes.Has("ptp")) kind = "ptp";
    if (call.method->stereotypes.Has("lin")) kind = "lin";
    if (kind.empty()) return std::nullopt;
    const MethodSignature* signature = program.FindSignature(call.method);
    if (signature == nullptr) return std::nullopt;
    for (std::size_t a = 0; a < signature->params.size() && a < call.call->arguments.size(); ++a) {
      if (signature->params[a].kind != Type::Kind::kPose) continue;
      MotionTarget target{kind, {}, Span{}};
      const ast::Expr& argument = *call.call->arguments[a];
      const ast::Expr* value = &argument;
      if (const auto* name = std::get_if<ast::NameRef>(&argument.node)) {
        value = nullptr;
        const ParamInfo* param = info.FindParam(name->name.name);
        if (incoming != nullptr) {
          for (const ast::Assignment& assignment : incoming->assignments) {
            if (assignment.parameter.name == name->name.name) value = assignment.value.get();
          }
        }
        if (value == nullptr && param != nullptr && param->decl->default_value) {
          value = param->decl->default_value.get();
        }
      }
      if (value != nullptr) {
        if (const auto* pose = std::get_if<ast::PoseRef>(&value->node)) {
          target.pose = pose->name.name;
          target.span = value->span;
        }
      }
      return target;
    }
  }
  return std::nullopt;
}

// One skill as the verifier walks it: the model of each node and the transitions into it.
struct SkillGraph {
  SkillGraph(const Program& program, const ModelSymbol& skill)
      : net(std::get<ast::Net>(skill.file->model)), info(program.info(&skill)) {
    for (std::size_t n = 0; n < net.nodes.size(); ++n) node_index[net.nodes[n].name.name] = n;
    for (const ast::Transition& t : net.transitions) incoming[t.target.name].push_back(&t);
  }
  const ModelSymbol* ModelOf(const std::string& node) const {
    auto it = node_index.find(node);
    return it == node_index.end() ? nullptr : info.node_models[it->second];
  }
  const std::vector<const ast::Transition*>& Incoming(const std::string& node) const {
    static const std::vector<const ast::Transition*> kNone;
    auto it = incoming.find(node);
    return it == incoming.end() ? kNone : it->second;
  }

  const ast::Net& net;
  const ModelInfo& info;
  std::map<std::string, std::size_t> node_index;
  std::map<std::string, std::vector<const ast::Transition*>> incoming;
};

class Verifier {
 public:
  Verifier(const Program& program, Cell& cell, const std::vector<bool>& requested,
           DiagnosticSink& sink, const VerifyOptions& options)
      : program_(program), cell_(cell), requested_(requested), sink_(sink), options_(options) {}

  void CheckBindings();
  void CheckPoses();
  void CheckMotions();
  void CheckGrasps();
  VerifyReport Take() { return std::move(report_); }

 private:
  bool Requested(const ModelSymbol& model) const {
    const FileId id = program_.models().files[model.file_index].id;
    return id < requested_.size() && requested_[id];
  }
  // The verdict of one taught pose, computed once: its configuration when reachable.
  struct PoseState {
    bool reachable = false;
    bool collision_free = false;  // motions to or from a colliding pose are not checked again
    Eigen::VectorXd q;
  };
  const PoseState& Pose(const std::string& name, Span use);
  void StateFindings(const std::string& name, const Eigen::VectorXd& q, Span use, Span taught,
                     PoseRow& row);

  const Program& program_;
  Cell& cell_;
  const std::vector<bool>& requested_;
  DiagnosticSink& sink_;
  const VerifyOptions& options_;
  VerifyReport report_;
  std::map<std::string, PoseState> poses_;
};

void Verifier::CheckBindings() {
  // Every robot API interface used by an action on the checked paths must be bound.
  std::set<const ModelSymbol*> actions;
  std::vector<const ModelSymbol*> work;
  for (const ModelSymbol& model : program_.symbols().models()) {
    if (Requested(model)) work.push_back(&model);
  }
  std::set<const ModelSymbol*> seen;
  while (!work.empty()) {
    const ModelSymbol* model = work.back();
    work.pop_back();
    if (!seen.insert(model).second) continue;
    if (model->kind == ast::ModelKind::kAction) actions.insert(model);
    for (const ModelSymbol* node : program_.info(model).node_models) {
      if (node) work.push_back(node);
    }
  }
  std::set<std::string> reported;
  for (const ModelSymbol* action : actions) {
    for (const ParamInfo& param : program_.info(action).params) {
      if (!param.type.is_robot_api()) continue;
      const std::string& name = param.type.interface->decl->name.name;
      if (cell_.binds.contains(name) || cell_.binds.contains(param.type.interface->qualified_name)) {
        continue;
      }
      if (!reported.insert(name).second) continue;
      Diagnostic& d = sink_.Report(Code::LR609, param.decl->type.span,
                                   "robot API interface `" + name + "` (parameter `" +
                                       param.decl->name.name + "` of action `" + action->name +
                                       "`) is not bound in workcell `" + cell_.ast->name.name + "`");
      d.notes.push_back({"the workcell is here", cell_.ast->name.span});
      d.help = "add `bind " + name + " -> " +
               (cell_.robot_name.empty() ? std::string("robot") : cell_.robot_name) +
               ";` to the workcell";
    }
  }
}

void Verifier::StateFindings(const std::string& name, const Eigen::VectorXd& q, Span use,
                             Span taught, PoseRow& row) {
  const auto& kin = *cell_.kinematics;
  const verification::StateCheck state = cell_.world->Check(q, true);
  row.clearance = state.clearance;
  row.closest = state.in_collision ? state.body_a + " – " + state.body_b
                                   : state.closest_a + " – " + state.closest_b;
  if (state.in_collision) {
    row.verdict = "collides";
    Diagnostic& d = sink_.Report(Code::LR602, use,
                                 "at taught pose `" + name + "` `" + state.body_a +
                                     "` collides with `" + state.body_b + "`");
    d.notes.push_back({"pose `" + name + "` is taught here", taught});
    d.notes.push_back({"joints " + Degrees(q), Span{}});
    return;
  }
  if (state.clearance < options_.min_clearance) {
    Diagnostic& d = sink_.Report(Code::LR607, use,
                                 "clearance at taught pose `" + name + "` is " +
                                     Meters(state.clearance) + " between `" + state.closest_a +
                                     "` and `" + state.closest_b + "`; the minimum is " +
                                     Meters(options_.min_clearance));
    d.notes.push_back({"pose `" + name + "` is taught here", taught});
  }
  // Joint-limit margins.
  double worst = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    const double margin = std::min(q[j] - kin.lower()[j], kin.upper()[j] - q[j]);
    worst = std::min(worst, margin);
    if (margin < options_.joint_limit_margin) {
      const auto& joint = kin.robot().joints[kin.robot().dof_joints[j]];
      char buffer[200];
      std::snprintf(buffer, sizeof buffer,
                    "at taught pose `%s` joint `%s` is %.1f° from its limit (%.0f°); the margin is "
                    "%.0f°",
                    name.c_str(), joint.name.c_str(), margin * 180 / M_PI,
                    (q[j] - kin.lower()[j] < kin.upper()[j] - q[j] ? kin.lower()[j] : kin.upper()[j]) *
                        180 / M_PI,
                    options_.joint_limit_margin * 180 / M_PI);
      Diagnostic& d = sink_.Report(Code::LR608, use, buffer);
      d.notes.push_back({"pose `" + name + "` is taught here", taught});
    }
  }
  row.worst_margin = worst;
}

const Verifier::PoseState& Verifier::Pose(const std::string& name, Span use) {
  if (auto it = poses_.find(name); it != poses_.end()) return it->second;
  PoseState& state = poses_[name];
  auto taught_it = cell_.poses.find(name);
  if (taught_it == cell_.poses.end()) return state;  // LR109, reported by check
  const TaughtPose& taught = taught_it->second;
  const auto& kin = *cell_.kinematics;
  PoseRow row;
  row.pose = name;
  row.clearance = std::numeric_limits<double>::quiet_NaN();
  if (taught.joints) {
    state.q = taught.q;
    for (Eigen::Index j = 0; j < state.q.size(); ++j) {
      if (state.q[j] < kin.lower()[j] - 1e-9 || state.q[j] > kin.upper()[j] + 1e-9) {
        const auto& joint = kin.robot().joints[kin.robot().dof_joints[j]];
        char buffer[200];
        std::snprintf(buffer, sizeof buffer,
                      "taught pose `%s` puts joint `%s` at %.1f°, outside its limits %.0f° to %.0f°",
                      name.c_str(), joint.name.c_str(), state.q[j] * 180 / M_PI,
                      kin.lower()[j] * 180 / M_PI, kin.upper()[j] * 180 / M_PI);
        Diagnostic& d = sink_.Report(Code::LR601, use, buffer);
        d.notes.push_back({"pose `" + name + "` is taught here", taught.span});
        row.verdict = "outside joint limits";
        row.joints = Degrees(state.q);
        report_.poses.push_back(row);
        return state;
      }
    }
  } else {
    bool accepted = false;
    const auto verdict = kin.Solve(
        taught.X_WT, cell_.home,
        [&](const Eigen::VectorXd& q) { return cell_.world->Free(q); }, &accepted);
    if (const auto* unreachable = std::get_if<verification::Unreachable>(&verdict)) {
      Diagnostic& d = sink_.Report(Code::LR601, use,
                                   "taught pose `" + name + "` is unreachable: " +
                                       unreachable->detail);
      d.notes.push_back({"pose `" + name + "` is taught here", taught.span});
      row.verdict = "unreachable";
      report_.poses.push_back(row);
      return state;
    }
    state.q = std::get<verification::Reachable>(verdict).q;
  }
  state.reachable = true;
  row.verdict = "ok";
  row.joints = Degrees(state.q);
  const std::size_t before = sink_.diagnostics().size();
  StateFindings(name, state.q, use, taught.span, row);
  state.collision_free = row.verdict != "collides";
  if (sink_.diagnostics().size() != before && row.verdict == "ok") row.verdict = "warning";
  report_.poses.push_back(row);
  return state;
}

void Verifier::CheckPoses() {
  // Every `@pose` in the checked models, in source order.
  struct Use {
    std::string file;
    std::uint32_t offset;
    std::string name;
    Span span;
  };
  std::vector<Use> uses;
  std::function<void(const ast::Expr*, const std::string&)> visit =
      [&](const ast::Expr* expr, const std::string& file) {
        if (expr == nullptr) return;
        if (const auto* pose = std::get_if<ast::PoseRef>(&expr->node)) {
          uses.push_back({file, expr->span.begin, pose->name.name, expr->span});
        } else if (const auto* unary = std::get_if<ast::UnaryExpr>(&expr->node)) {
          visit(unary->operand.get(), file);
        } else if (const auto* binary = std::get_if<ast::BinaryExpr>(&expr->node)) {
          visit(binary->lhs.get(), file);
          visit(binary->rhs.get(), file);
        } else if (const auto* member = std::get_if<ast::MemberExpr>(&expr->node)) {
          visit(member->base.get(), file);
          for (const auto& argument : member->arguments) visit(argument.get(), file);
        }
      };
  for (const ModelSymbol& model : program_.symbols().models()) {
    if (!Requested(model)) continue;
    const std::string& file = program_.models().files[model.file_index].display_path;
    const ast::ParameterBlock* parameters = nullptr;
    if (const auto* net = std::get_if<ast::Net>(&model.file->model)) {
      parameters = &net->parameters;
      for (const ast::Transition& t : net->transitions) {
        for (const ast::Assignment& a : t.assignments) visit(a.value.get(), file);
      }
    } else if (const auto* action = std::get_if<ast::Action>(&model.file->model)) {
      parameters = &action->parameters;
    }
    if (parameters) {
      for (const ast::ParameterDecl& p : parameters->parameters) visit(p.default_value.get(), file);
    }
  }
  std::sort(uses.begin(), uses.end(), [](const Use& a, const Use& b) {
    return std::tie(a.file, a.offset) < std::tie(b.file, b.offset);
  });
  for (const Use& use : uses) Pose(use.name, use.span);
}

void Verifier::CheckMotions() {
  const auto& kin = *cell_.kinematics;
  verification::MotionOptions motion_options;
  motion_options.resolution = options_.resolution;
  std::set<std::tuple<std::string, std::string, std::string>> checked;
  for (const ModelSymbol& model : program_.symbols().models()) {
    if (!Requested(model) || model.kind != ast::ModelKind::kSkill) continue;
    const SkillGraph graph(program_, model);
    const ast::Net& net = graph.net;
    for (const ast::Transition& t : net.transitions) {
      const ModelSymbol* to_model = graph.ModelOf(t.target.name);
      if (to_model == nullptr || to_model->kind != ast::ModelKind::kAction) continue;
      const auto to = TargetOf(program_, *to_model, &t);
      if (!to || to->pose.empty()) continue;
      for (const ast::TransitionSource& source : t.sources) {
        const ModelSymbol* from_model = graph.ModelOf(source.node.name);
        if (from_model == nullptr || from_model->kind != ast::ModelKind::kAction) continue;
        for (const ast::Transition* in : graph.Incoming(source.node.name)) {
          const auto from = TargetOf(program_, *from_model, in);
          if (!from || from->pose.empty() || from->pose == to->pose) continue;
          if (!checked.insert({from->pose, to->pose, to->kind}).second) continue;
          const PoseState& a = Pose(from->pose, from->span);
          const PoseState& b = Pose(to->pose, to->span);
          // A finding at either end is the root cause; the motion is not checked on top of it.
          if (!a.reachable || !a.collision_free || !b.reachable || !b.collision_free) continue;
          MotionRow row{model.name, from->pose, to->pose, to->kind, "ok", 0, 0};
          MotionCheck check;
          Eigen::VectorXd q_target;
          if (to->kind == "ptp") {
            auto taught = cell_.poses.find(to->pose);
            if (taught == cell_.poses.end()) continue;
            if (taught->second.joints) {
              q_target = taught->second.q;
            } else {
              bool accepted = false;
              const auto verdict = kin.Solve(
                  taught->second.X_WT, a.q,
                  [&](const Eigen::VectorXd& q) { return cell_.world->Free(q); },
                  &accepted);
              if (!std::holds_alternative<verification::Reachable>(verdict)) {
                Pose(to->pose, to->span);  // reports LR601 once
                continue;
              }
              q_target = std::get<verification::Reachable>(verdict).q;
            }
            check = verification::CheckPtp(*cell_.world, kin, a.q, q_target, motion_options);
          } else {
            auto taught = cell_.poses.find(to->pose);
            if (taught == cell_.poses.end()) continue;
            const Eigen::Isometry3d X_target =
                taught->second.joints ? kin.X_WT(taught->second.q) : taught->second.X_WT;
            check = verification::CheckLin(*cell_.world, kin, a.q, X_target, motion_options);
            q_target = check.q_end.size() ? check.q_end : a.q;
          }
          row.samples = check.samples;
          for (Eigen::Index j = 0; j < q_target.size() && q_target.size() == a.q.size(); ++j) {
            const double velocity = kin.robot().joints[kin.robot().dof_joints[j]].velocity;
            if (velocity > 0) row.duration = std::max(row.duration, std::abs(q_target[j] - a.q[j]) / velocity);
          }
          char percent[16];
          std::snprintf(percent, sizeof percent, "%.0f%%", 100 * check.fraction);
          const std::string motion = "motion from `" + from->pose + "` to `" + to->pose + "` (" +
                                     to->kind + ", `" + source.node.name + "` -> `" +
                                     t.target.name + "` in skill `" + model.name + "`)";
          if (check.verdict == MotionCheck::Verdict::kCollides) {
            const auto detour = verification::PlanDetour(*cell_.world, kin, a.q, q_target,
                                                         {options_.plan_budget, 1});
            if (detour) {
              Diagnostic& d = sink_.Report(Code::LR603, to->span,
                                           motion + " collides at " + percent + " of its path: `" +
                                               check.body_a + "` with `" + check.body_b + "`");
              std::string via;
              for (std::size_t w = 1; w + 1 < detour->size(); ++w) {
                via += (via.empty() ? "" : ", then ") + Degrees((*detour)[w]);
              }
              d.help = "a collision-free route exists via " +
                       (via.empty() ? std::string("a different joint path") : "joints " + via) +
                       "; teach these as via poses and move through them";
              d.notes.push_back({"the path was checked every " + Meters(options_.resolution) +
                                     " of robot motion",
                                 Span{}});
              row.verdict = "collides (detour found)";
            } else {
              Diagnostic& d = sink_.Report(Code::LR604, to->span,
                                           motion + " collides at " + percent + " of its path (`" +
                                               check.body_a + "` with `" + check.body_b +
                                               "`), and no collision-free path was found");
              char budget[64];
              std::snprintf(budget, sizeof budget, "RRTConnect searched for %.1f s",
                            options_.plan_budget);
              d.notes.push_back({budget, Span{}});
              row.verdict = "no path";
            }
          } else if (check.verdict != MotionCheck::Verdict::kFree) {
            Diagnostic& d = sink_.Report(Code::LR605, to->span, "linear " + motion + ": " + check.detail);
            d.help = "make it a joint-space motion (`<<ptp>>`) or move the pose away from the "
                     "singularity";
            row.verdict = check.verdict == MotionCheck::Verdict::kSingular ? "singular" : "leaves workspace";
          }
          report_.motions.push_back(row);
        }
      }
    }
  }
}

// True when one of the action's exits says that nothing was grasped: its condition negates a
// boolean `<<sensor>>` query (`!gripper.holding()`). The simulation then takes that outcome.
bool HasEmptyGraspOutcome(const ast::Action& action, const ModelInfo& info) {
  for (const ast::ExitRule& exit : action.exits) {
    const auto* negation = std::get_if<ast::UnaryExpr>(&exit.condition->node);
    if (negation == nullptr || negation->op != ast::UnaryOp::kNot) continue;
    const auto* call = std::get_if<ast::MemberExpr>(&negation->operand->node);
    if (call == nullptr || !call->is_call) continue;
    for (const CallSite& site : info.rule_calls) {
      if (site.call == call && site.method->stereotypes.Has("sensor")) return true;
    }
  }
  return false;
}

void Verifier::CheckGrasps() {
  if (!cell_.world->has_grasp_zone()) return;
  for (const ModelSymbol& model : program_.symbols().models()) {
    if (!Requested(model) || model.kind != ast::ModelKind::kSkill) continue;
    const SkillGraph graph(program_, model);
    const ast::Net& net = graph.net;
    for (const ast::Transition& t : net.transitions) {
      const ModelSymbol* grasp = graph.ModelOf(t.target.name);
      if (grasp == nullptr || grasp->kind != ast::ModelKind::kAction) continue;
      const ModelInfo& grasp_info = program_.info(grasp);
      const bool is_grasp = std::any_of(
          grasp_info.execution_calls.begin(), grasp_info.execution_calls.end(),
          [](const CallSite& c) { return c.robot_api && c.method->stereotypes.Has("grasp"); });
      if (!is_grasp) continue;
      const auto& grasp_ast = std::get<ast::Action>(grasp->file->model);
      if (HasEmptyGraspOutcome(grasp_ast, grasp_info)) continue;
      for (const ast::TransitionSource& source : t.sources) {
        const ModelSymbol* motion = graph.ModelOf(source.node.name);
        if (motion == nullptr || motion->kind != ast::ModelKind::kAction) continue;
        for (const ast::Transition* in : graph.Incoming(source.node.name)) {
          const auto where = TargetOf(program_, *motion, in);
          if (!where || where->pose.empty()) continue;
          const PoseState& state = Pose(where->pose, where->span);
          if (!state.reachable || !state.collision_free) continue;
          if (!cell_.world->ObjectsInGraspZone(state.q).empty()) continue;
          Diagnostic& d = sink_.Report(
              Code::LR606, t.target.span,
              "`" + t.target.name + "` (action `" + grasp->name + "`) closes the gripper at pose `" +
                  where->pose + "`, where no object lies between the fingers, and `" +
                  grasp->name + "` has no outcome for an empty grasp");
          d.notes.push_back({"pose `" + where->pose + "` is taught here",
                             cell_.poses.at(where->pose).span});
          d.help = "teach the pose where the object is, or give `" + grasp->name +
                   "` an exit such as `exit empty: !gripper.holding();` and handle it";
        }
      }
    }
  }
}

}  // namespace

auto Verify(const Program& program, const ModelSymbol& workcell,
            const std::vector<bool>& requested, SourceManager& sources, DiagnosticSink& sink,
            const VerifyOptions& options) -> VerifyReport {
  const auto& cell_ast = std::get<ast::Workcell>(workcell.file->model);
  const std::string& path = program.models().files[workcell.file_index].display_path;
  std::unique_ptr<Cell> cell = verification::BuildCell(cell_ast, path, sources, sink, options);
  if (!cell->world) return {};
  Verifier verifier(program, *cell, requested, sink, options);
  verifier.CheckBindings();
  verifier.CheckPoses();
  verifier.CheckMotions();
  verifier.CheckGrasps();
  VerifyReport report = verifier.Take();
  report.world_built = true;
  char method[160];
  std::snprintf(method, sizeof method,
                "resolution-bounded sampling: no point of the robot moves more than %.1f mm between "
                "collision checks",
                options.resolution * 1000);
  report.method = method;
  return report;
}

std::string RenderVerifyTables(const VerifyReport& report) {
  std::string out = "\n| pose | verdict | joints | min clearance | closest bodies |\n|---|---|---|---:|---|\n";
  char buffer[64];
  for (const PoseRow& row : report.poses) {
    if (std::isfinite(row.clearance)) {
      std::snprintf(buffer, sizeof buffer, "%.1f mm", row.clearance * 1000);
    } else {
      std::snprintf(buffer, sizeof buffer, "-");
    }
    out += "| " + row.pose + " | " + row.verdict + " | " + row.joints + " | " + buffer + " | " +
           row.closest + " |\n";
  }
  out += "\n| skill | from | to | kind | verdict | states checked | duration |\n|---|---|---|---|---|---:|---:|\n";
  for (const MotionRow& row : report.motions) {
    std::snprintf(buffer, sizeof buffer, "%.2f s", row.duration);
    out += "| " + row.skill + " | " + row.from + " | " + row.to + " | " + row.kind + " | " +
           row.verdict + " | " + std::to_string(row.samples) + " | " + buffer + " |\n";
  }
  if (!report.method.empty()) out += "\nmotions: " + report.method + "\n";
  return out;
}

}  // namespace lr
