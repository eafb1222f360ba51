#include "verification/internal/certified_motion.h"

#include <algorithm>
#include <limits>

namespace lr::verification {
namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

// A pair whose certificate is this far used up is measured again while the robot is placed for
// another pair anyway: one placement (the forward kinematics) then serves several pairs.
constexpr double kRenewAt = 0.75;

}  // namespace

MotionCertifier::MotionCertifier(const CollisionWorld& world, const RobotModel& robot,
                                 bool allow_contacts)
    : pairs_(world, robot, allow_contacts),
      budget_(pairs_.size(), 0.0),
      rate_(pairs_.size(), 0.0),
      from_(pairs_.size(), 0.0),
      until_(pairs_.size(), 0.0) {}

// Measures pair `p` at fraction `t` of the current segment (the robot placed there): true when
// it may collide; otherwise its certificate runs until its distance could be used up.
bool MotionCertifier::Measure(std::size_t p, double t) {
  ++measurements_;
  const double margin = pairs_.Margin(p);
  if (margin <= std::max(kContactFraction * pairs_.tolerance(p), kDistanceAccuracy)) return true;
  budget_[p] = margin;
  from_[p] = t;
  until_[p] = rate_[p] > 0 ? t + margin / rate_[p] : kNever;
  return false;
}

std::optional<MotionCertifier::Contact> MotionCertifier::Start(const Eigen::VectorXd& q) {
  q_ = q;
  pairs_.Place(q);
  ++placements_;
  std::fill(rate_.begin(), rate_.end(), 0.0);
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    if (Measure(p, 0)) return Contact{0, p};
  }
  return std::nullopt;
}

std::optional<MotionCertifier::Contact> MotionCertifier::Advance(const Eigen::VectorXd& q1) {
  const Eigen::VectorXd delta = q1 - q_;
  const std::size_t n = pairs_.size();
  for (std::size_t p = 0; p < n; ++p) {
    rate_[p] = pairs_.Bound(p, delta);
    from_[p] = 0;
    until_[p] = rate_[p] > 0 ? budget_[p] / rate_[p] : kNever;
  }
  while (n > 0) {
    const double t = *std::min_element(until_.begin(), until_.end());
    if (t >= 1) break;
    pairs_.Place(q_ + t * delta);
    ++placements_;
    for (std::size_t p = 0; p < n; ++p) {
      if (until_[p] > t + (1 - kRenewAt) * (until_[p] - from_[p])) continue;
      if (Measure(p, t)) return Contact{t, p};
    }
  }
  // What is left of each certificate at q1.
  for (std::size_t p = 0; p < n; ++p) {
    if (rate_[p] > 0) budget_[p] = (until_[p] - 1) * rate_[p];
  }
  q_ = q1;
  return std::nullopt;
}

}  // namespace lr::verification
