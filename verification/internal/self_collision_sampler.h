#pragma once
// Self-collision statistics over random configurations of every moving joint of a robot (and a
// tool mounted on it): the sampling behind the collision matrix (collision_matrix.h) and the
// "collide in 97 % of random configurations" note of self-collision findings. FCL stays in the
// .cc.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "verification/collision_matrix.h"
#include "verification/internal/link_graph.h"
#include "verification/internal/robot_model.h"

namespace lr::verification {

/// Two links as indices into the sampler's `LinkGraph` (robot links first, then the tool's);
/// link_a < link_b.
struct LinkPair {
  int link_a = -1, link_b = -1;
};

class SelfCollisionSampler {
 public:
  /// Penetration depth (m) up to which two links count as touching, not colliding: FCL reports
  /// surfaces that merely touch (links modelled flush against each other) as a collision.
  static constexpr double kContactTolerance = 1e-4;

  /// The robot's moving joints that are not mimic joints are sampled (its `dof` assignment is
  /// ignored); `tool` (optional, may be null) has its root fixed to robot link `mount_link` at
  /// `X_MountTool` (the tool's root frame in the mount link's frame) and its joints at their
  /// `fixed_value`. Meshes are loaded here; one that cannot be read leaves its link without that
  /// shape. `threads` 0: std::thread::hardware_concurrency(). `robot` and `tool` are copied.
  /// @throws std::invalid_argument when `tool` is given and `mount_link` is no robot link.
  SelfCollisionSampler(const RobotModel& robot, const RobotModel* tool = nullptr,
                       int mount_link = -1,
                       const Eigen::Isometry3d& X_MountTool = Eigen::Isometry3d::Identity(),
                       unsigned threads = 0);
  ~SelfCollisionSampler();
  SelfCollisionSampler(const SelfCollisionSampler&) = delete;
  SelfCollisionSampler& operator=(const SelfCollisionSampler&) = delete;

  const LinkGraph& graph() const;
  /// The pairs that are sampled: both links have geometry, they lie on different rigid bodies
  /// and are not adjacent (`LinkGraph::Adjacent`). Ordered by (link_a, link_b).
  const std::vector<LinkPair>& pairs() const;
  /// The robot joints (indices into `robot.joints`) that are sampled, in URDF order.
  const std::vector<int>& sampled_joints() const;

  /// The configuration of random sample `index`: one value per sampled joint (rad, m), uniform
  /// within its limits ([-pi, pi] for a continuous joint). It depends only on (seed, index), so
  /// the statistics do not depend on the number of threads or the standard library.
  std::vector<double> Configuration(std::uint64_t seed, std::size_t index) const;
  /// For each of `pairs()`, in how many of the random configurations 0 … samples-1 of `seed` it
  /// collides (penetration deeper than kContactTolerance).
  std::vector<std::size_t> Sample(std::size_t samples, std::uint64_t seed) const;
  /// For each of `pairs()`, whether it collides at the all-zero configuration, each joint value
  /// clamped into its limits (MoveIt's "Default").
  std::vector<bool> CollidesAtZero() const;
  /// The fraction (0 … 1) of `samples` random configurations in which links `link_a` and
  /// `link_b` collide, sampling only that pair: 1000 samples take a few ms for primitives and
  /// small meshes, about 0.3 s for a cylinder that overlaps a 11k-triangle mesh (iiwa links 5, 7).
  /// @throws std::invalid_argument when a name is no link of the robot or the tool, or
  /// `samples` is 0.
  double PairCollisionRate(const std::string& link_a, const std::string& link_b,
                           std::size_t samples = 1000, std::uint64_t seed = 1) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// MoveIt's classification of every pair of links with geometry: Adjacent (one rigid body, or
/// `LinkGraph::Adjacent`), Always (colliding in >= 95 % of `samples`), Default (colliding at the
/// zero configuration), Never (colliding in none), else checked. Always is tried before
/// Default (MoveIt tries Default first): a pair that overlaps everywhere is reported as such,
/// not as an accident of the zero configuration. Names in the result are the links' names.
/// @throws std::invalid_argument when `samples` is 0.
CollisionMatrix ClassifyPairs(const SelfCollisionSampler& sampler, std::size_t samples,
                              std::uint64_t seed);

}  // namespace lr::verification
