#include "verification/internal/segment_sweep.h"

#include <algorithm>
#include <limits>

namespace lr::verification {
namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

// A pair whose certificate is this far used up is measured again while the robot is placed for
// another pair anyway (as in certified_motion.cc).
constexpr double kRenewAt = 0.75;

}  // namespace

SegmentSweep::SegmentSweep(const CollisionWorld& world, const RobotModel& robot)
    : world_(world),
      pairs_(world, robot, /*allow_contacts=*/false),
      rate_(pairs_.size(), 0.0),
      from_(pairs_.size(), 0.0),
      until_(pairs_.size(), 0.0) {}

Eigen::VectorXd SegmentSweep::Interpolate(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                                          unsigned i, unsigned n) {
  // RealVectorStateSpace::interpolate: from + (to - from) * t, with t = i / n in double.
  const double t = static_cast<double>(i) / static_cast<double>(n);
  Eigen::VectorXd q(q0.size());
  for (Eigen::Index j = 0; j < q0.size(); ++j) q[j] = q0[j] + (q1[j] - q0[j]) * t;
  return q;
}

bool SegmentSweep::InnerStatesFree(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                                   unsigned n) {
  const Eigen::VectorXd delta = q1 - q0;
  const std::size_t count = pairs_.size();
  for (std::size_t p = 0; p < count; ++p) {
    rate_[p] = pairs_.Bound(p, delta);
    from_[p] = 0;
    until_[p] = -1;  // unmeasured: due at the first inner state
  }
  if (count == 0) return true;  // nothing that could collide
  // A colliding segment mostly collides well inside: its midpoint and quarter points, checked
  // first, end most such sweeps at once (the answer does not depend on the order).
  if (n >= 8) {
    for (const unsigned k : {n / 2, n / 4, 3 * n / 4}) {
      ++checks_;
      if (!world_.Free(Interpolate(q0, q1, k, n))) return false;
    }
  }
  unsigned i = 1;
  while (i < n) {
    const double t = static_cast<double>(i) / static_cast<double>(n);
    const double certified = *std::min_element(until_.begin(), until_.end());
    if (t <= certified) {
      // Every pair is certified apart up to `certified`: on to the first state beyond it.
      if (certified >= 1) return true;
      unsigned next = static_cast<unsigned>(certified * n);
      while (next < n && static_cast<double>(next) / static_cast<double>(n) <= certified) ++next;
      i = std::max(next, i + 1);
      continue;
    }
    const Eigen::VectorXd q = Interpolate(q0, q1, i, n);
    pairs_.Place(q);
    ++placements_;
    bool near = false;
    for (std::size_t p = 0; p < count; ++p) {
      if (until_[p] >= t && until_[p] > t + (1 - kRenewAt) * (until_[p] - from_[p])) continue;
      ++measurements_;
      const double distance = pairs_.Distance(p);
      from_[p] = t;
      if (distance > kClearDistance) {
        until_[p] = rate_[p] > 0 ? t + (distance - kClearDistance) / rate_[p] : kNever;
      } else {
        near = true;
        // A pair whose bodies do not move relative to each other judges alike at every state:
        // once this state is checked, it is settled for the segment. Any other near pair is
        // measured again at the next state.
        until_[p] = rate_[p] > 0 ? t : kNever;
      }
    }
    if (near) {
      ++checks_;
      if (!world_.Free(q)) return false;
    }
    ++i;
  }
  return true;
}

}  // namespace lr::verification
