#include "verification/internal/motion.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>

#include "verification/internal/certified_motion.h"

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

// Records a collision the certifier found, at path fraction `t`.
void RecordContact(const MotionCertifier& certifier, std::size_t pair, double t,
                   MotionCheck& result) {
  result.verdict = MotionCheck::Verdict::kCollides;
  result.fraction = t;
  result.body_a = certifier.pairs().body_a(pair);
  result.body_b = certifier.pairs().body_b(pair);
}

// A PTP certified by conservative advancement. Its path is the sampled check's (a motion at a
// Cartesian speed lasts as long as the TCP's way along it), up to where a pair collides.
MotionCheck CertifyPtp(const CollisionWorld& world, const Kinematics& kinematics,
                       const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                       const MotionOptions& options, std::size_t steps) {
  MotionCheck result;
  result.q_end = q1;
  MotionCertifier certifier(world, kinematics.robot(), options.allow_contacts);
  std::optional<MotionCertifier::Contact> contact = certifier.Start(q0);
  if (!contact) contact = certifier.Advance(q1);
  result.samples = certifier.placements();
  for (std::size_t s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) / static_cast<double>(steps);
    result.path.push_back(q0 + t * (q1 - q0));
    if (contact && t >= contact->t) break;
  }
  if (contact) RecordContact(certifier, contact->pair, contact->t, result);
  return result;
}

// What one joint step of a compliant motion meets: nothing, a contact the workcell allows (a
// push ends there), or a collision.
struct StepOutcome {
  enum Kind { kClear, kContact, kCollision } kind = kClear;
  std::string body_a, body_b;
};

// Judges the joint steps of a compliant motion, sampled or certified.
class CompliantSteps {
 public:
  CompliantSteps(const CollisionWorld& world, const RobotModel& robot, const MotionOptions& options,
                 bool push)
      : world_(world), push_(push) {
    if (options.checking != MotionChecking::kCertified) return;
    // A push watches every pair, the allowed ones for the contact that ends it; a turn only
    // those that may not touch.
    certifier_.emplace(world, robot, /*allow_contacts=*/!push);
    const CollisionWorld::CheckedPairs forbidden = world.PairsChecked(true);
    for (const CollisionWorld::CheckedPair& pair : forbidden.pairs) {
      forbidden_.insert({*forbidden.parts[pair.a].body, *forbidden.parts[pair.b].body});
    }
  }

  // The start: the sampled check takes it as given, the certifier measures from it.
  StepOutcome Start(const Eigen::VectorXd& q0) {
    if (!certifier_) return {};
    return Judge(certifier_->Start(q0));
  }

  StepOutcome Step(const Eigen::VectorXd& q, const Eigen::VectorXd& next, std::size_t joint_steps) {
    if (certifier_) return Judge(certifier_->Advance(next));
    for (std::size_t k = 1; k <= joint_steps; ++k) {
      const Eigen::VectorXd qs = q + (static_cast<double>(k) / joint_steps) * (next - q);
      ++samples_;
      const StateCheck strict = world_.Check(qs, false, false);
      if (!strict.in_collision) continue;
      const StateCheck allowed = world_.Check(qs, false, true);
      if (allowed.in_collision) {
        return {StepOutcome::kCollision, allowed.body_a, allowed.body_b};
      }
      if (push_) return {StepOutcome::kContact, strict.body_a, strict.body_b};
    }
    return {};
  }

  std::size_t samples() const { return certifier_ ? certifier_->placements() : samples_; }

 private:
  StepOutcome Judge(const std::optional<MotionCertifier::Contact>& contact) const {
    if (!contact) return {};
    const std::string& a = certifier_->pairs().body_a(contact->pair);
    const std::string& b = certifier_->pairs().body_b(contact->pair);
    const bool allowed = !forbidden_.contains({a, b});
    return {allowed ? StepOutcome::kContact : StepOutcome::kCollision, a, b};
  }

  const CollisionWorld& world_;
  bool push_;
  std::optional<MotionCertifier> certifier_;
  std::set<std::pair<std::string, std::string>> forbidden_;  // pairs that may never touch
  std::size_t samples_ = 0;
};

}  // namespace

MotionCheck CheckPtp(const CollisionWorld& world, const Kinematics& kinematics,
                     const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                     const MotionOptions& options) {
  const std::vector<double> radii = world.SweepRadii();
  const std::size_t steps = StepsFor(radii, q1 - q0, options.resolution);
  if (options.checking == MotionChecking::kCertified) {
    return CertifyPtp(world, kinematics, q0, q1, options, steps);
  }
  MotionCheck result;
  result.q_end = q1;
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
  // Certified: one certifier along the whole line, so that each step starts from the distances
  // the step before left.
  std::optional<MotionCertifier> certifier;
  if (options.checking == MotionChecking::kCertified) {
    certifier.emplace(world, kinematics.robot(), options.allow_contacts);
    if (const auto contact = certifier->Start(q0)) {
      RecordContact(*certifier, contact->pair, 0, result);
      result.samples = certifier->placements();
      return result;
    }
  }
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
    if (certifier) {
      const auto contact = certifier->Advance(next);
      result.samples = certifier->placements();
      if (contact) {
        RecordContact(*certifier, contact->pair, t, result);
        return result;
      }
    } else {
      for (std::size_t k = 1; k <= joint_steps; ++k) {
        const Eigen::VectorXd qs = q + (static_cast<double>(k) / joint_steps) * (next - q);
        if (CollidesAt(world, qs, t, options.allow_contacts, result)) return result;
      }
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
  // A push ends at the contact it seeks; a turn goes on through the contacts allowed.
  const bool push = translation != 0;
  CompliantSteps judge(world, kinematics.robot(), options, push);
  Eigen::VectorXd q = q0;
  IkOptions ik;
  ik.max_iterations = 50;
  result.path.push_back(q0);
  StepOutcome outcome = judge.Start(q0);
  double t = 0;
  for (std::size_t s = 1; s <= steps && outcome.kind == StepOutcome::kClear; ++s) {
    t = static_cast<double>(s) / static_cast<double>(steps);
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
    outcome = judge.Step(q, next, joint_steps);
    if (outcome.kind != StepOutcome::kClear) break;
    q = next;
    result.path.push_back(q);
  }
  result.samples = judge.samples();
  result.q_end = q;
  if (outcome.kind == StepOutcome::kCollision) {
    result.verdict = MotionCheck::Verdict::kCollides;
    result.fraction = t;
    result.body_a = outcome.body_a;
    result.body_b = outcome.body_b;
  } else if (outcome.kind == StepOutcome::kContact) {
    result.stopped = true;
    result.fraction = t;
    result.stop_reason = "contact of `" + outcome.body_a + "` with `" + outcome.body_b + "`";
  }
  return result;
}

}  // namespace lr::verification
