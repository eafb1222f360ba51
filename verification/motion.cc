#include "verification/internal/motion.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lr::verification {
namespace {

// Number of steps so that no point moves more than `resolution` per step.
std::size_t StepsFor(const std::vector<double>& radii, const Eigen::VectorXd& delta,
                     double resolution) {
  double bound = 0;
  for (Eigen::Index j = 0; j < delta.size(); ++j) bound += std::abs(delta[j]) * radii[j];
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(bound / resolution)));
}

// Checks one state of a motion at path fraction `t`; on collision records it in `result`.
bool CollidesAt(const CollisionWorld& world, const Eigen::VectorXd& q, double t,
                bool allow_contacts, MotionCheck& result) {
  ++result.samples;
  const StateCheck check = world.Check(q, false, allow_contacts);
  if (!check.in_collision) return false;
  result.verdict = MotionCheck::Verdict::kCollides;
  result.fraction = t;
  result.body_a = check.body_a;
  result.body_b = check.body_b;
  return true;
}

}  // namespace

MotionCheck CheckPtp(const CollisionWorld& world, const Kinematics& /*kinematics: the world places the robot*/,
                     const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                     const MotionOptions& options) {
  MotionCheck result;
  result.q_end = q1;
  const std::vector<double> radii = world.SweepRadii();
  const std::size_t steps = StepsFor(radii, q1 - q0, options.resolution);
  for (std::size_t s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) / static_cast<double>(steps);
    const Eigen::VectorXd q = q0 + t * (q1 - q0);
    result.path.push_back(q);
    if (CollidesAt(world, q, t, options.allow_contacts, result)) return result;
  }
  return result;
}

MotionCheck CheckLin(const CollisionWorld& world, const Kinematics& kinematics,
                     const Eigen::VectorXd& q0, const Eigen::Isometry3d& X_WT_target,
                     const MotionOptions& options) {
  MotionCheck result;
  const Eigen::Isometry3d X_WT_start = kinematics.X_WT(q0);
  const Eigen::Quaterniond r0(X_WT_start.linear());
  const Eigen::Quaterniond r1(X_WT_target.linear());
  const double length = (X_WT_target.translation() - X_WT_start.translation()).norm();
  const double angle = r0.angularDistance(r1);
  // The TCP path is sampled at half the resolution, and every step is checked in joint space
  // with the PTP bound between the IK solutions, so no gap is left.
  const std::size_t steps =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(
                                   std::max(length, angle * 0.3) / (0.5 * options.resolution))));
  const std::vector<double> radii = world.SweepRadii();
  Eigen::VectorXd q = q0;
  IkOptions ik;
  ik.max_iterations = 50;
  result.path.push_back(q0);
  for (std::size_t s = 1; s <= steps; ++s) {
    const double t = static_cast<double>(s) / static_cast<double>(steps);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = X_WT_start.translation() + t * (X_WT_target.translation() - X_WT_start.translation());
    X.linear() = r0.slerp(t, r1).toRotationMatrix();
    Eigen::VectorXd next = q;
    if (!kinematics.Descend(X, next, true, ik)) {
      result.verdict = MotionCheck::Verdict::kLeavesWorkspace;
      result.fraction = t;
      char buffer[128];
      std::snprintf(buffer, sizeof buffer,
                    "no joint configuration within the limits follows the line at %.0f%% of it",
                    100 * t);
      result.detail = buffer;
      return result;
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(kinematics.Jacobian(next));
    const double sigma_min = svd.singularValues().minCoeff();
    // A joint jump: the joints move much more than the TCP step needs.
    const std::size_t joint_steps = StepsFor(radii, next - q, options.resolution);
    // Two rules, and the finding says which fired, with its value and threshold: the Jacobian's
    // smallest singular value, and a joint jump (the joints move more between two TCP steps of
    // half the resolution than 8 resolution steps of the robot, as near a singularity or a
    // branch change).
    constexpr std::size_t kMaxJointSteps = 8;
    if (sigma_min < options.min_singular_value || joint_steps > kMaxJointSteps) {
      result.verdict = MotionCheck::Verdict::kSingular;
      result.fraction = t;
      char buffer[240];
      if (sigma_min < options.min_singular_value) {
        std::snprintf(buffer, sizeof buffer,
                      "the arm passes a singularity at %.0f%% of the line: the smallest singular "
                      "value of the Jacobian is %.2g, below the threshold %.2g",
                      100 * t, sigma_min, options.min_singular_value);
      } else {
        Eigen::Index joint = 0;
        const double jump = (next - q).cwiseAbs().maxCoeff(&joint);
        const Joint& j = kinematics.robot().joints[kinematics.robot().dof_joints[joint]];
        const double allowed = static_cast<double>(kMaxJointSteps) * options.resolution;
        std::snprintf(buffer, sizeof buffer,
                      "the joints jump at %.0f%% of the line: `%s` turns %.1f° for a TCP step of "
                      "%.1f mm, moving the robot %.1f mm where %.1f mm is the most (8 steps of "
                      "the %.1f mm resolution)",
                      100 * t, j.name.c_str(), jump * 180 / M_PI, 0.5 * options.resolution * 1000,
                      static_cast<double>(joint_steps) * options.resolution * 1000, allowed * 1000,
                      options.resolution * 1000);
      }
      result.detail = buffer;
      return result;
    }
    for (std::size_t k = 1; k <= joint_steps; ++k) {
      const Eigen::VectorXd qs = q + (static_cast<double>(k) / joint_steps) * (next - q);
      if (CollidesAt(world, qs, t, options.allow_contacts, result)) return result;
    }
    q = next;
    result.path.push_back(q);
  }
  result.q_end = q;
  return result;
}

MotionCheck CheckCompliant(const CollisionWorld& world, const Kinematics& kinematics,
                           const Eigen::VectorXd& q0, double translation, double rotation,
                           const Eigen::Vector3d& axis, const MotionOptions& options) {
  MotionCheck result;
  result.q_end = q0;
  const Eigen::Isometry3d X_WT_start = kinematics.X_WT(q0);
  const std::size_t steps = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(std::max(std::abs(translation), std::abs(rotation) * 0.3) /
                                            (0.5 * options.resolution))));
  const std::vector<double> radii = world.SweepRadii();
  Eigen::VectorXd q = q0;
  IkOptions ik;
  ik.max_iterations = 50;
  result.path.push_back(q0);
  for (std::size_t s = 1; s <= steps; ++s) {
    const double t = static_cast<double>(s) / static_cast<double>(steps);
    const Eigen::Isometry3d X = X_WT_start * Eigen::Translation3d(t * translation * axis) *
                                Eigen::AngleAxisd(t * rotation, axis);
    Eigen::VectorXd next = q;
    const bool followed = kinematics.Descend(X, next, true, ik);
    const std::size_t joint_steps = followed ? StepsFor(radii, next - q, options.resolution) : 0;
    if (!followed || joint_steps > 8) {
      result.stopped = true;
      result.fraction = t;
      result.stop_reason = "the joint limits";
      break;
    }
    bool contact = false;
    for (std::size_t k = 1; k <= joint_steps && !contact; ++k) {
      const Eigen::VectorXd qs = q + (static_cast<double>(k) / joint_steps) * (next - q);
      ++result.samples;
      const StateCheck strict = world.Check(qs, false, false);
      if (!strict.in_collision) continue;
      const StateCheck allowed = world.Check(qs, false, true);
      if (allowed.in_collision) {
        result.verdict = MotionCheck::Verdict::kCollides;
        result.fraction = t;
        result.body_a = allowed.body_a;
        result.body_b = allowed.body_b;
        result.q_end = q;
        return result;
      }
      // A push ends at the contact it seeks; a turn goes on through the contacts allowed.
      if (translation == 0) continue;
      contact = true;
      result.stopped = true;
      result.fraction = t;
      result.stop_reason = "contact of `" + strict.body_a + "` with `" + strict.body_b + "`";
    }
    if (contact) break;
    q = next;
    result.path.push_back(q);
  }
  result.q_end = q;
  return result;
}

}  // namespace lr::verification
