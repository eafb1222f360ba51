#pragma once
// Forward and inverse kinematics of a robot chain with its tool centre point, in the world frame
// (Drake monogram notation: X_WT is the pose of the TCP frame T in the world W).

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <variant>

#include "verification/internal/robot_model.h"

namespace lr::verification {

struct Reachable {
  Eigen::VectorXd q;
};

struct Unreachable {
  enum class Reason { kBeyondReach, kJointLimits, kOrientation };
  Reason reason;
  std::string detail;  // with units: "0.93 m from the shoulder; the arm reaches 0.82 m"
};

using IkVerdict = std::variant<Reachable, Unreachable>;

struct IkOptions {
  double position_tolerance = 1e-4;                    // m (0.1 mm)
  double orientation_tolerance = 0.01 * M_PI / 180.0;  // rad (0.01°)
  int max_iterations = 50;
  int restarts = 60;  // deterministic seeds after the start configuration
  /// When the start and the restarts find no solution at all: the same seeds again with the
  /// limits held, then this many over the whole joint ranges; the first solution, accepted or
  /// not, stops them (they look for reachability, not for a better solution).
  int search_restarts = 240;
  /// Solve in closed form when the chain has a structure for it (a 6R arm with a spherical
  /// wrist, ik_closed_form.h), the numerical search being the fallback; false: the numerical
  /// search alone (the agreement tests and the benchmark compare the two).
  bool closed_form = true;
};

class SphericalWristIk;

class Kinematics {
 public:
  /// `X_WB`: the robot base in the world; `X_ET`: the TCP in link `tcp_link` (the tool's mount
  /// link; -1: the chain's tip link). Joints between the root and `tcp_link` that are not degrees
  /// of freedom sit at their fixed (or mimicked) positions.
  Kinematics(const RobotModel& robot, const Eigen::Isometry3d& X_WB,
             const Eigen::Isometry3d& X_ET, int tcp_link = -1);
  ~Kinematics();

  const RobotModel& robot() const { return robot_; }
  std::size_t dof() const { return robot_.dof(); }
  /// Joint limits; an unbounded (continuous) joint has -inf and +inf.
  Eigen::VectorXd lower() const { return lower_; }
  Eigen::VectorXd upper() const { return upper_; }
  /// The range restarts and samplers draw joint `j` from: its limits, or one turn about `center`
  /// for an unbounded joint.
  std::pair<double, double> SampleRange(Eigen::Index j, double center = 0) const;
  /// The margin (rad or m) of joint `j` at value `value` to its nearer limit; +inf unbounded.
  double Margin(Eigen::Index j, double value) const;

  Eigen::Isometry3d X_WT(const Eigen::VectorXd& q) const;
  /// Geometric Jacobian of the TCP in the world frame: rows vx vy vz wx wy wz.
  Eigen::MatrixXd Jacobian(const Eigen::VectorXd& q) const;
  /// Poses of all robot links in the world.
  std::vector<Eigen::Isometry3d> X_WL(const Eigen::VectorXd& q) const;

  /// Inverse kinematics within joint limits. A chain with a closed-form structure (closed_form())
  /// is solved that way: every branch, each checked by FK, the best by the rule below; else (and
  /// when no branch is accepted) numerically, from `q_from` then from deterministic restarts.
  /// The solution nearest `q_from` among those found is returned, one that keeps every joint 5°
  /// from its limits winning over one that does not. `accept` (e.g. "collision-free") filters
  /// solutions; a rejected one is returned only if no accepted one is found, with `accepted`
  /// false.
  IkVerdict Solve(const Eigen::Isometry3d& X_WT_target, const Eigen::VectorXd& q_from,
                  const std::function<bool(const Eigen::VectorXd&)>& accept = {},
                  bool* accepted = nullptr, const IkOptions& options = {}) const;
  /// One damped-least-squares descent from `seed`; true when converged within tolerance. With
  /// `respect_limits` each step is clamped into the limits (the motion checks follow lines with
  /// this, and Solve's first search). Solve's reachability search also holds a joint at a limit
  /// its step would pass and solves the step again without it (Limits::kHold).
  bool Descend(const Eigen::Isometry3d& X_WT_target, Eigen::VectorXd& q, bool respect_limits,
               const IkOptions& options) const;
  /// The closed-form solver the chain's structure allows, or null.
  const SphericalWristIk* closed_form() const { return closed_form_.get(); }

  /// Distance from the shoulder to `p_W`, and the arm's reach from the shoulder: the largest
  /// distance of the TCP from the shoulder within the joint limits, found by seeded sampling and
  /// refined by local ascent (computed once).
  std::pair<double, double> ShoulderDistanceAndReach(const Eigen::Vector3d& p_W) const;

 private:
  const RobotModel& robot_;
  Eigen::Isometry3d X_WB_;
  Eigen::Isometry3d X_ET_;
  Eigen::VectorXd lower_, upper_;
  std::vector<int> chain_;  // joints from the root to the TCP link, root first
  Eigen::Vector3d ShoulderPoint() const;
  double Reach() const;
  mutable std::once_flag reach_once_;
  mutable double reach_ = 0;
  // The chain for the IK inner loop: each moving joint with the fixed transform before it (the
  // base, fixed joints and the joint's own origin folded in), then the fixed tail to the TCP.
  struct Step {
    Eigen::Matrix3d R;
    Eigen::Vector3d p;
    Eigen::Vector3d axis;
    int joint;
    int dof;
    int unit_axis;  // 0–2: axis is +x, +y, +z; 3–5: -x, -y, -z; -1: any other direction
    bool prismatic;
  };
  std::vector<Step> steps_;
  Eigen::Matrix3d R_tail_;
  Eigen::Vector3d p_tail_;
  std::unique_ptr<SphericalWristIk> closed_form_;
  enum class Limits { kIgnore, kClamp, kHold };
  bool Descent(const Eigen::Isometry3d& X_WT_target, Eigen::VectorXd& q, Limits limits,
               const IkOptions& options) const;
  bool WithinTolerance(const Eigen::Isometry3d& X_WT_target, const Eigen::VectorXd& q,
                       const IkOptions& options) const;

 public:
  /// The closed-form solutions for `X_WT_target` within the joint limits, each checked by FK:
  /// per branch the turns of the angles nearest `q_from`, and the nearest that keep every joint
  /// 5° from its limits when those differ; empty without a closed form.
  std::vector<Eigen::VectorXd> ClosedFormSolutions(const Eigen::Isometry3d& X_WT_target,
                                                   const Eigen::VectorXd& q_from,
                                                   const IkOptions& options = {}) const;

 public:
  /// Fixed-capacity types for the IK inner loop (no heap allocation per iteration).
  static constexpr int kMaxDof = 16;
  using JacobianMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof>;
  /// The TCP pose and its Jacobian in one walk along the chain.
  void ForwardWithJacobian(const Eigen::VectorXd& q, Eigen::Isometry3d& X_WT,
                           JacobianMatrix& J) const;
};

/// Roll-pitch-yaw, extrinsic X-Y-Z: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d RotationFromRpy(double roll, double pitch, double yaw);

}  // namespace lr::verification
