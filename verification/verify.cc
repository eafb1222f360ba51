// The verify driver: bindings and taught poses. Motions and grasps are checked along every
// path by the simulation (sim/).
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
  return KinematicCell::Degrees(Joints(q.data(), q.data() + q.size()));
}

std::string Meters(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f mm", value * 1000);
  return buffer;
}

class Verifier {
 public:
  Verifier(const Program& program, KinematicCell& kinematic_cell,
           const std::vector<bool>& requested, DiagnosticSink& sink, const VerifyOptions& options)
      : program_(program),
        kinematic_cell_(kinematic_cell),
        cell_(kinematic_cell.internal()),
        requested_(requested),
        sink_(sink),
        options_(options) {}

  void CheckBindings();
  void CheckPoses();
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
  KinematicCell& kinematic_cell_;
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
  row.clearance = state.in_collision ? std::numeric_limits<double>::quiet_NaN() : state.clearance;
  row.closest = state.in_collision ? state.body_a + " – " + state.body_b
                                   : state.closest_a + " – " + state.closest_b;
  if (state.in_collision) {
    row.verdict = "collides";
    row.penetration = state.penetration;
    Diagnostic& d = sink_.Report(Code::LR602, use,
                                 "at taught pose `" + name + "` `" + state.body_a +
                                     "` collides with `" + state.body_b + "` (" +
                                     Meters(state.penetration) + " deep)");
    d.notes.push_back({"pose `" + name + "` is taught here", taught});
    d.notes.push_back({"joints " + Degrees(q), Span{}});
    d.joints.assign(q.data(), q.data() + q.size());
    if (state.self_collision) kinematic_cell_.ExplainSelfCollision(state.body_a, state.body_b, d);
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
  // Joint-limit margins (an unbounded joint has none to keep).
  double worst = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < q.size(); ++j) worst = std::min(worst, kin.Margin(j, q[j]));
  for (const KinematicCell::TightJoint& tight :
       kinematic_cell_.TightJoints(Joints(q.data(), q.data() + q.size()))) {
    char buffer[200];
    std::snprintf(buffer, sizeof buffer,
                  "at taught pose `%s` joint `%s` is %.1f° from its limit (%.0f°); the margin is "
                  "%.0f°",
                  name.c_str(), tight.joint.c_str(), tight.margin * 180 / M_PI,
                  tight.limit * 180 / M_PI, options_.joint_limit_margin * 180 / M_PI);
    Diagnostic& d = sink_.Report(Code::LR608, use, buffer);
    d.notes.push_back({"pose `" + name + "` is taught here", taught});
    d.joints.assign(q.data(), q.data() + q.size());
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
        row.q = Joints(state.q.data(), state.q.data() + state.q.size());
        row.solved_from = "taught joints";
        report_.poses.push_back(row);
        return state;
      }
    }
    row.solved_from = taught.from_srdf ? "SRDF group state" : "taught joints";
  } else if (cell_.failed_poses.contains(name)) {
    // A Cartesian `home` without IK solution: LR601 at the workcell's pose, where every run
    // starts (BuildCell), and not once more here.
    row.verdict = "unreachable";
    report_.poses.push_back(row);
    return state;
  } else {
    // The same solve as the simulation's first motion from `home`: one answer per start. A
    // Cartesian `home` was solved once from zero joints (or its `near`) when the cell was built:
    // that is where every run starts.
    KinematicCell::PoseSolution solution;
    if (name == "home" && cell_.home_solved) {
      solution.reachable = true;
      solution.q = Joints(cell_.home.data(), cell_.home.data() + cell_.home.size());
    } else {
      solution = kinematic_cell_.Solve(
          name, Joints(cell_.home.data(), cell_.home.data() + cell_.home.size()),
          kinematic_cell_.InitialLayout());
    }
    if (!solution.reachable) {
      Diagnostic& d = sink_.Report(Code::LR601, use,
                                   "taught pose `" + name + "` is unreachable: " + solution.why);
      d.notes.push_back({"pose `" + name + "` is taught here", taught.span});
      row.verdict = "unreachable";
      report_.poses.push_back(row);
      return state;
    }
    state.q = Eigen::Map<const Eigen::VectorXd>(solution.q.data(),
                                                static_cast<Eigen::Index>(solution.q.size()));
    const bool from_home = cell_.has_home && !(name == "home" && cell_.home_solved);
    row.solved_from = taught.near ? "IK near " + Degrees(*taught.near)
                                  : std::string(from_home ? "IK from `home`" : "IK from zero joints");
  }
  state.reachable = true;
  row.verdict = "ok";
  row.joints = Degrees(state.q);
  row.q = Joints(state.q.data(), state.q.data() + state.q.size());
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

}  // namespace

auto Verify(const Program& program, KinematicCell& cell, const std::vector<bool>& requested,
            DiagnosticSink& sink) -> VerifyReport {
  if (!cell.usable()) return {};
  const VerifyOptions& options = cell.options();
  Verifier verifier(program, cell, requested, sink, options);
  verifier.CheckBindings();
  verifier.CheckPoses();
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

std::unique_ptr<KinematicCell> BuildKinematicCell(const Program& program,
                                                  const ModelSymbol& workcell,
                                                  SourceManager& sources, DiagnosticSink& sink,
                                                  const VerifyOptions& options) {
  const auto& cell_ast = std::get<ast::Workcell>(workcell.file->model);
  const std::string& path = program.models().files[workcell.file_index].display_path;
  return KinematicCell::Build(cell_ast, path, sources, sink, options);
}

std::string RenderVerifyTables(const VerifyReport& report) {
  std::string out =
      "\n| pose | verdict | joints | solved from | min clearance | closest bodies |\n"
      "|---|---|---|---|---:|---|\n";
  char buffer[64];
  for (const PoseRow& row : report.poses) {
    if (row.verdict == "collides") {
      std::snprintf(buffer, sizeof buffer, "%.1f mm deep", row.penetration * 1000);
    } else if (std::isfinite(row.clearance)) {
      std::snprintf(buffer, sizeof buffer, "%.1f mm", row.clearance * 1000);
    } else {
      std::snprintf(buffer, sizeof buffer, "-");
    }
    out += "| " + row.pose + " | " + row.verdict + " | " + row.joints + " | " + row.solved_from +
           " | " + buffer + " | " + row.closest + " |\n";
  }
  out += "\n| action | from | to | kind | holding | verdict | states checked | duration |\n|---|---|---|---|---|---|---:|---:|\n";
  for (const MotionRow& row : report.motions) {
    std::snprintf(buffer, sizeof buffer, "%.2f s", row.duration);
    out += "| " + row.where + " | " + row.from + " | " + row.to + " | " + row.kind + " | " +
           (row.held.empty() ? "-" : row.held) + " | " + row.verdict + " | " +
           std::to_string(row.samples) + " | " + buffer + " |\n";
  }
  if (!report.method.empty()) out += "\nmotions: " + report.method + "\n";
  return out;
}

}  // namespace lr
