// The verify driver: bindings and taught poses. Motions and grasps are checked along every
// path by the simulation (sim/).
#include "verification/verify.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "verification/internal/workcell_world.h"

namespace lr {
namespace {

using verification::Cell;
using verification::TaughtPose;

Joints JointsOf(const Eigen::VectorXd& q) { return Joints(q.data(), q.data() + q.size()); }

std::string Degrees(const Eigen::VectorXd& q) { return KinematicCell::Degrees(JointsOf(q)); }

std::string Meters(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f mm", value * 1000);
  return buffer;
}

class Verifier {
 public:
  Verifier(KinematicCell& kinematic_cell, const KinematicDemands& demands, DiagnosticSink& sink,
           const VerifyOptions& options)
      : kinematic_cell_(kinematic_cell),
        cell_(kinematic_cell.internal()),
        demands_(demands),
        sink_(sink),
        options_(options) {}

  void CheckBindings();
  void CheckPoses();
  VerifyReport Take() { return std::move(report_); }

 private:
  // One taught pose on its way to its row: where it stands before the state check, which
  // runs for every pose at once (over `--jobs` threads), and its findings after it, in use
  // order.
  struct PendingPose {
    enum class Step { kOutsideLimits, kHomeFailed, kUnreachable, kCheck };
    std::string name;
    Span use;
    const TaughtPose* taught = nullptr;
    Step step = Step::kCheck;
    PoseRow row;
    Eigen::VectorXd q;
    Eigen::Index joint = -1;  // kOutsideLimits: the first joint outside its limits
    std::string why;          // kUnreachable
    verification::StateCheck state;  // kCheck
  };
  // Where IK for Cartesian pose `name` starts: the simulation's first motion from `home` solves
  // it from there (one answer per start, KinematicCell::Solve keeps it). A Cartesian `home`
  // itself was solved from zero joints (or its `near`) when the cell was built: that is where
  // every run starts.
  Joints StartFor(const std::string& name) const {
    const bool is_solved_home = name == "home" && cell_.home_solved;
    return is_solved_home ? Joints(kinematic_cell_.dof(), 0.0) : JointsOf(cell_.home);
  }
  std::optional<PendingPose> Prepare(const std::string& name, Span use);
  void Emit(PendingPose& pose);
  void StateFindings(PendingPose& pose);

  KinematicCell& kinematic_cell_;
  Cell& cell_;
  const KinematicDemands& demands_;
  DiagnosticSink& sink_;
  const VerifyOptions& options_;
  VerifyReport report_;
  std::set<std::string> solved_;  // poses with a row
};

void Verifier::CheckBindings() {
  // Every robot API interface used by an action on the checked paths must be bound.
  std::set<std::string> reported;
  const WorkcellValue& workcell = cell_.workcell;
  for (const KinematicDemands::InterfaceUse& use : demands_.interfaces) {
    if (cell_.binds.contains(use.interface) || cell_.binds.contains(use.qualified_interface)) {
      continue;
    }
    if (!reported.insert(use.interface).second) continue;
    Diagnostic& d = sink_.Report(Code::LR609, use.type_span,
                                 "robot API interface `" + use.interface + "` (parameter `" +
                                     use.parameter + "` of action `" + use.action +
                                     "`) is not bound in workcell `" + workcell.name.name + "`");
    d.notes.push_back({"the workcell is here", workcell.name.span});
    d.help = "add `bind " + use.interface + " -> " +
             (cell_.robot_name.empty() ? std::string("robot") : cell_.robot_name) +
             ";` to the workcell";
  }
}

void Verifier::StateFindings(PendingPose& pose) {
  const std::string& name = pose.name;
  const Eigen::VectorXd& q = pose.q;
  const Span use = pose.use;
  const Span taught = pose.taught->span;
  PoseRow& row = pose.row;
  const auto& kin = *cell_.kinematics;
  const verification::StateCheck& state = pose.state;
  row.clearance = state.in_collision ? std::numeric_limits<double>::quiet_NaN() : state.clearance;
  row.closest = state.in_collision ? std::pair(state.body_a, state.body_b)
                                   : std::pair(state.closest_a, state.closest_b);
  if (state.in_collision) {
    row.verdict = PoseVerdict::kCollides;
    row.penetration = state.penetration;
    Diagnostic& d = sink_.Report(Code::LR602, use,
                                 "at taught pose `" + name + "` `" + state.body_a +
                                     "` collides with `" + state.body_b + "` (" +
                                     Meters(state.penetration) + " deep)");
    d.notes.push_back({"pose `" + name + "` is taught here", taught});
    d.notes.push_back({"joints " + Degrees(q), Span{}});
    d.joints = JointsOf(q);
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
  for (const KinematicCell::TightJoint& tight : kinematic_cell_.TightJoints(JointsOf(q))) {
    char buffer[200];
    std::snprintf(buffer, sizeof buffer,
                  "at taught pose `%s` joint `%s` is %.1f° from its limit (%.0f°); the margin is "
                  "%.0f°",
                  name.c_str(), tight.joint.c_str(), tight.margin * 180 / M_PI,
                  tight.limit * 180 / M_PI, options_.joint_limit_margin * 180 / M_PI);
    Diagnostic& d = sink_.Report(Code::LR608, use, buffer);
    d.notes.push_back({"pose `" + name + "` is taught here", taught});
    d.joints = JointsOf(q);
  }
  row.worst_margin = worst;
}

// The row of one taught pose, made once, at its first use: everything up to its state check.
auto Verifier::Prepare(const std::string& name, Span use) -> std::optional<PendingPose> {
  if (!solved_.insert(name).second) return std::nullopt;
  const std::optional<PoseId> id = kinematic_cell_.FindPose(name);
  if (!id || !kinematic_cell_.HasPose(*id)) return std::nullopt;  // LR109 by check, or LR610
  PendingPose pose;
  pose.name = name;
  pose.use = use;
  pose.taught = &cell_.poses[IndexOf(*id)];
  const TaughtPose& taught = *pose.taught;
  const auto& kin = *cell_.kinematics;
  PoseRow& row = pose.row;
  row.pose = name;
  row.clearance = std::numeric_limits<double>::quiet_NaN();
  if (taught.joints) {
    const Eigen::VectorXd& q = taught.q;
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      if (q[j] < kin.lower()[j] - 1e-9 || q[j] > kin.upper()[j] + 1e-9) {
        pose.step = PendingPose::Step::kOutsideLimits;
        pose.joint = j;
        row.verdict = PoseVerdict::kOutsideJointLimits;
        row.q = JointsOf(q);
        row.solved_from = PoseSource::kTaughtJoints;
        return pose;
      }
    }
    pose.q = q;
    row.solved_from = taught.from_srdf ? PoseSource::kSrdfGroupState : PoseSource::kTaughtJoints;
  } else if (taught.failed) {
    // A Cartesian `home` without IK solution: LR601 at the workcell's pose, where every run
    // starts (KinematicCell::Build), and not once more here.
    pose.step = PendingPose::Step::kHomeFailed;
    row.verdict = PoseVerdict::kUnreachable;
    return pose;
  } else {
    const bool is_solved_home = name == "home" && cell_.home_solved;
    const KinematicCell::PoseSolution solution =
        kinematic_cell_.Solve(*id, StartFor(name), kinematic_cell_.InitialLayout());
    if (!solution.reachable) {
      pose.step = PendingPose::Step::kUnreachable;
      pose.why = solution.why;
      row.verdict = PoseVerdict::kUnreachable;
      return pose;
    }
    pose.q = Eigen::Map<const Eigen::VectorXd>(solution.q.data(),
                                               static_cast<Eigen::Index>(solution.q.size()));
    if (taught.near) {
      row.solved_from = PoseSource::kIkNear;
      row.near = JointsOf(*taught.near);
    } else {
      row.solved_from = cell_.has_home && !is_solved_home ? PoseSource::kIkFromHome
                                                          : PoseSource::kIkFromZeroJoints;
    }
  }
  row.verdict = PoseVerdict::kOk;
  row.q = JointsOf(pose.q);
  return pose;
}

// The findings and the row of one prepared pose.
void Verifier::Emit(PendingPose& pose) {
  const std::string& name = pose.name;
  const TaughtPose& taught = *pose.taught;
  switch (pose.step) {
    case PendingPose::Step::kOutsideLimits: {
      const auto& kin = *cell_.kinematics;
      const Eigen::Index j = pose.joint;
      const auto& joint = kin.robot().joints[kin.robot().dof_joints[j]];
      char buffer[200];
      std::snprintf(buffer, sizeof buffer,
                    "taught pose `%s` puts joint `%s` at %.1f°, outside its limits %.0f° to %.0f°",
                    name.c_str(), joint.name.c_str(), taught.q[j] * 180 / M_PI,
                    kin.lower()[j] * 180 / M_PI, kin.upper()[j] * 180 / M_PI);
      Diagnostic& d = sink_.Report(Code::LR601, pose.use, buffer);
      d.notes.push_back({"pose `" + name + "` is taught here", taught.span});
      break;
    }
    case PendingPose::Step::kHomeFailed: break;
    case PendingPose::Step::kUnreachable: {
      Diagnostic& d = sink_.Report(Code::LR601, pose.use,
                                   "taught pose `" + name + "` is unreachable: " + pose.why);
      d.notes.push_back({"pose `" + name + "` is taught here", taught.span});
      break;
    }
    case PendingPose::Step::kCheck: {
      const std::size_t before = sink_.diagnostics().size();
      StateFindings(pose);
      if (sink_.diagnostics().size() != before && pose.row.verdict == PoseVerdict::kOk) {
        pose.row.verdict = PoseVerdict::kWarning;
      }
      break;
    }
  }
  report_.poses.push_back(std::move(pose.row));
}

void Verifier::CheckPoses() {
  // The Cartesian poses' IK first, each solved ahead on its own thread (the same start and
  // layout as Prepare asks below, which then finds the answers).
  const ObjectLayout initial = kinematic_cell_.InitialLayout();
  std::vector<KinematicCell::SolveQuery> queries;
  std::set<std::string> asked;
  for (const KinematicDemands::PoseUse& use : demands_.poses) {
    if (!asked.insert(use.pose).second) continue;
    const std::optional<PoseId> id = kinematic_cell_.FindPose(use.pose);
    if (!id || !kinematic_cell_.HasPose(*id)) continue;
    const TaughtPose& taught = cell_.poses[IndexOf(*id)];
    if (taught.joints || taught.failed) continue;
    queries.push_back({*id, StartFor(use.pose), initial});
  }
  kinematic_cell_.PrefetchSolutions(queries);
  std::vector<PendingPose> poses;
  for (const KinematicDemands::PoseUse& use : demands_.poses) {
    if (std::optional<PendingPose> pose = Prepare(use.pose, use.span)) {
      poses.push_back(std::move(*pose));
    }
  }
  // The state checks (collision and clearance), one world per thread.
  kinematic_cell_.ForEach(poses.size(), initial, [&](Cell& cell, std::size_t i) {
    if (poses[i].step == PendingPose::Step::kCheck) poses[i].state = cell.world->Check(poses[i].q, true);
  });
  for (PendingPose& pose : poses) Emit(pose);
}

}  // namespace

auto Verify(KinematicCell& cell, const KinematicDemands& demands, DiagnosticSink& sink)
    -> VerifyReport {
  if (!cell.usable()) return {};
  const VerifyOptions& options = cell.options();
  Verifier verifier(cell, demands, sink, options);
  verifier.CheckBindings();
  verifier.CheckPoses();
  VerifyReport report = verifier.Take();
  report.world_built = true;
  if (options.motions == MotionChecking::kCertified) {
    report.method =
        "certified by conservative advancement: FCL distances and a bound on how far any point of "
        "the robot, tool and held object moves leave no configuration along a motion unchecked";
  } else {
    char method[160];
    std::snprintf(method, sizeof method,
                  "resolution-bounded sampling: no point of the robot moves more than %.1f mm "
                  "between collision checks",
                  options.resolution * 1000);
    report.method = method;
  }
  return report;
}

}  // namespace lr
