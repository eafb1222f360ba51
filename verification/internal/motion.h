#pragma once
// Checking motions for collisions without gaps, and planning detours with OMPL.

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "verification/internal/collision_world.h"
#include "verification/internal/kinematics.h"

namespace lr::verification {

struct MotionCheck {
  enum class Verdict { kFree, kCollides, kSingular, kLeavesWorkspace };
  Verdict verdict = Verdict::kFree;
  double fraction = 0;        // where along the path the problem is (0..1)
  std::string body_a, body_b;  // kCollides
  std::string detail;          // kSingular, kLeavesWorkspace
  std::size_t samples = 0;     // states checked
  Eigen::VectorXd q_end;       // the configuration reached (LIN: from IK along the line)
  std::vector<Eigen::VectorXd> path;  // the checked states (for clearance plots and replay)
  bool stopped = false;        // a compliant motion ended before its full displacement
  std::string stop_reason;     // "contact of `screw` with `fixture`", "joint limits"
};

struct MotionOptions {
  double resolution = 0.002;  // m: no point of the robot moves more between two checks
  bool allow_contacts = false;
  double min_singular_value = 1e-3;
};

/// Joint-space straight line from `q0` to `q1`, sampled so that no point of the robot, tool or
/// attached object moves more than `resolution` between checks (a bound from SweepRadii).
MotionCheck CheckPtp(const CollisionWorld& world, const Kinematics& kinematics,
                     const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                     const MotionOptions& options = {});

/// Cartesian straight line of the TCP (position linear, orientation slerp) from FK(q0) to
/// `X_WT_target`, followed with IK at each step.
MotionCheck CheckLin(const CollisionWorld& world, const Kinematics& kinematics,
                     const Eigen::VectorXd& q0, const Eigen::Isometry3d& X_WT_target,
                     const MotionOptions& options = {});

/// A compliant motion: the TCP moves `translation` along `axis` (in its own frame) while it
/// turns by `rotation` about that axis, followed with IK. A motion with a translation (a push) ends early,
/// in contact, at the last state before a pair the workcell allows to touch would touch; a pure
/// rotation turns on through allowed contacts. Any motion ends where no configuration within the
/// joint limits follows the path. A pair that touches without being allowed is a collision.
MotionCheck CheckCompliant(const CollisionWorld& world, const Kinematics& kinematics,
                           const Eigen::VectorXd& q0, double translation, double rotation,
                           const Eigen::Vector3d& axis, const MotionOptions& options = {});

struct PlanOptions {
  double time_budget = 1.0;  // s
  unsigned seed = 1;
};

/// A collision-free joint-space path from `q0` to `q1` found with OMPL's RRTConnect and
/// simplified, as waypoints including both ends; nullopt when none is found in the budget.
std::optional<std::vector<Eigen::VectorXd>> PlanDetour(const CollisionWorld& world,
                                                       const Kinematics& kinematics,
                                                       const Eigen::VectorXd& q0,
                                                       const Eigen::VectorXd& q1,
                                                       const PlanOptions& options = {});

}  // namespace lr::verification
