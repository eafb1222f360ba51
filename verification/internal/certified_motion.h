#pragma once
// Conservative advancement along a joint path of straight segments (`--motions certified`,
// docs/verification.md): every pair of bodies the state check tests keeps a certificate, the
// distance it had when last measured, and is measured again only where the motion bound
// (PairDistances::Bound) could have used that distance up. No configuration between two
// measurements is left unjudged, whatever the resolution.

#include <Eigen/Dense>
#include <cstddef>
#include <optional>
#include <vector>

#include "verification/internal/collision_distance.h"

namespace lr::verification {

class MotionCertifier {
 public:
  /// The pairs `world.Check(q, false, allow_contacts)` tests, in the world's current state.
  MotionCertifier(const CollisionWorld& world, const RobotModel& robot, bool allow_contacts);

  /// Where a pair comes within kContactFraction of its contact tolerance of colliding: at
  /// fraction `t` of the segment being advanced along (0 for Start).
  struct Contact {
    double t = 0;
    std::size_t pair = 0;
  };
  /// A pair is taken as colliding when its margin (PairDistances::Margin) is at most this
  /// fraction of its contact tolerance: it overlaps by at least 90 % of the tolerance. Nothing
  /// closer than that is ever missed, and advancement always moves on by a tenth of a
  /// tolerance at least, so it ends.
  static constexpr double kContactFraction = 0.1;

  /// Starts the path at `q`: measures every pair there.
  std::optional<Contact> Start(const Eigen::VectorXd& q);
  /// Moves on along the straight joint segment from where the path is to `q1`: nullopt when no
  /// pair collides on it (the path is then at `q1`), else the first place where one may.
  /// @pre Start was called.
  std::optional<Contact> Advance(const Eigen::VectorXd& q1);

  const PairDistances& pairs() const { return pairs_; }
  /// Configurations at which distances were measured.
  std::size_t placements() const { return placements_; }
  /// Pair distances measured.
  std::size_t measurements() const { return measurements_; }

 private:
  bool Measure(std::size_t p, double t);

  PairDistances pairs_;
  Eigen::VectorXd q_;           // where the path is
  std::vector<double> budget_;  // per pair: how much its distance may shrink from q_ on (m)
  std::vector<double> rate_;    // per pair: its Bound along the current segment
  std::vector<double> from_;    // per pair: where on the segment it was measured last
  std::vector<double> until_;   // per pair: how far along the segment its certificate holds
  std::size_t placements_ = 0;
  std::size_t measurements_ = 0;
};

}  // namespace lr::verification
