#pragma once
// Whether every state of a discretised joint segment is collision-free, with the answer checking
// each state with CollisionWorld::Free would give, but checking few of them: the midpoint and
// quarter points first (where a colliding segment mostly fails), then only the states near
// contact, since a pair of bodies whose distance, less the motion bound since it was measured
// (PairDistances::Bound), stays above kClearDistance cannot collide at the states in between.
// The detour search's motion validator (detour.cc), so that its detours stay the same while it
// checks far fewer states.

#include <Eigen/Dense>
#include <cstddef>
#include <vector>

#include "verification/internal/collision_distance.h"

namespace lr::verification {

class SegmentSweep {
 public:
  /// A pair this far apart (m) is apart for FCL's collision test too, with a wide margin over
  /// its numerical noise; closer than that, the state is checked as it is.
  static constexpr double kClearDistance = 1e-4;

  /// The pairs `world.Free` tests, in the world's current state; `robot` is the world's robot.
  SegmentSweep(const CollisionWorld& world, const RobotModel& robot);

  /// The state at `i / n` of the way from `q0` to `q1`, computed as OMPL's RealVectorStateSpace
  /// interpolates (bit for bit).
  static Eigen::VectorXd Interpolate(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                                     unsigned i, unsigned n);
  /// True when `world.Free(Interpolate(q0, q1, i, n))` for every 0 < i < n.
  bool InnerStatesFree(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, unsigned n);

  /// States checked with `Free`, configurations placed for distances, distances measured.
  std::size_t checks() const { return checks_; }
  std::size_t placements() const { return placements_; }
  std::size_t measurements() const { return measurements_; }

 private:
  const CollisionWorld& world_;
  PairDistances pairs_;
  std::vector<double> rate_, from_, until_;  // per pair, along the current segment
  std::size_t checks_ = 0, placements_ = 0, measurements_ = 0;
};

}  // namespace lr::verification
