#pragma once
// Distances between the pairs of bodies a CollisionWorld checks, and bounds on how much each
// distance can shrink along a straight joint-space segment: what conservative advancement
// (`--motions certified`, docs/verification.md) and the detour search's skipping of states
// that cannot collide need.

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "verification/internal/collision_world.h"
#include "verification/internal/robot_model.h"

namespace lr::verification {

/// FCL reports distances to within this (m): its GJK tolerance. Distances are taken this much
/// shorter than reported, so that a bound built on them stays a bound.
inline constexpr double kDistanceAccuracy = 1e-6;

class PairDistances {
 public:
  /// The pairs `world.Check(q, false, allow_contacts)` tests, in the state the world is in now
  /// (what it holds, what it ignores); `robot` is the world's robot. The world must outlive this.
  PairDistances(const CollisionWorld& world, const RobotModel& robot, bool allow_contacts);

  std::size_t size() const { return pairs_.size(); }
  /// Places the robot, tool and held object at `q`: Margin and Distance are then taken at `q`.
  void Place(const Eigen::VectorXd& q) const { world_.Place(q); }
  /// How far pair `p` is from colliding as `Check` judges it, at the placed configuration (m):
  /// its distance plus its contact tolerance, or, when it overlaps, the tolerance minus the
  /// depth `Check` measures. Negative: `Check` finds the pair colliding.
  double Margin(std::size_t p) const;
  /// The distance of pair `p` at the placed configuration less kDistanceAccuracy (m); 0 or
  /// less when it touches or overlaps.
  double Distance(std::size_t p) const;
  /// How much pair `p`'s distance can shrink along the straight joint segment from any `q` to
  /// `q + delta` (m): Σ_j |delta_j| · lever_j, where lever_j bounds how far any point of either
  /// body lies from joint j's axis (1 for a prismatic joint), counting only the joints that
  /// move one body relative to the other.
  double Bound(std::size_t p, const Eigen::VectorXd& delta) const;
  double tolerance(std::size_t p) const { return pairs_[p].tolerance; }
  const std::string& body_a(std::size_t p) const { return *parts_[pairs_[p].a].body; }
  const std::string& body_b(std::size_t p) const { return *parts_[pairs_[p].b].body; }

 private:
  const CollisionWorld& world_;
  std::vector<CollisionWorld::CheckedPart> parts_;
  std::vector<CollisionWorld::CheckedPair> pairs_;
  std::vector<Eigen::VectorXd> levers_;  // per pair, per degree of freedom (m/rad, or 1)
};

}  // namespace lr::verification
