#pragma once
/// The self-collision matrix of a robot (and a tool mounted on it), as MoveIt's setup assistant
/// generates it: which pairs of links never need a collision check, and why. Behind
/// `lightrocks robot acm`. No Eigen, FCL or urdfdom in this header.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/source.h"

namespace lr {

/// Why a pair of links is (not) checked, in the order the classification tries them.
enum class PairReason {
  kAdjacent,  ///< one rigid body, or bodies one joint apart (looking through links without
              ///< geometry)
  kAlways,    ///< collide in at least 95 % of the random configurations
  kDefault,   ///< collide at the all-zero configuration (clamped into the joint limits)
  kNever,     ///< collide in none of the random configurations
  kChecked,   ///< none of the above: the pair must be checked
};

struct ClassifiedPair {
  std::string link_a, link_b;  ///< link_a < link_b (byte order of the names)
  PairReason reason = PairReason::kChecked;
  /// In how many of the random configurations the pair collides (0 for pairs of one rigid body
  /// and adjacent pairs, which are not sampled).
  std::size_t collisions = 0;
};

struct CollisionMatrix {
  std::string robot_name;
  /// Every pair of links that both have collision geometry, sorted by (link_a, link_b).
  std::vector<ClassifiedPair> pairs;
  std::size_t links_with_geometry = 0;
  std::size_t sampled_pairs = 0;  ///< pairs on different rigid bodies that are not adjacent
  std::size_t samples = 0;        ///< random configurations drawn
  std::uint64_t seed = 0;
};

struct CollisionMatrixOptions {
  std::string robot_urdf;
  std::string tool_urdf;   ///< empty: no tool
  std::string mount_link;  ///< the robot link the tool's root is fixed to (identity pose)
  std::vector<std::pair<std::string, std::string>> packages;  ///< `package://NAME` -> folder
  /// @pre at least 1
  std::size_t samples = 10'000;
  std::uint64_t seed = 1;
  unsigned threads = 0;  ///< 0: std::thread::hardware_concurrency()
};

/// Loads the robot (and the tool) and classifies every pair of links with geometry; every moving
/// joint of the robot (fingers too) is sampled, mimic joints follow their leader, the tool's
/// joints stay at their fixed position. The same options give the same matrix.
/// Unreadable or broken URDFs and an unknown mount link are LR610 findings in `sink`; nullopt then.
/// @throws std::invalid_argument when `samples` is 0.
std::optional<CollisionMatrix> ComputeCollisionMatrix(const CollisionMatrixOptions& options,
                                                      SourceManager& sources, DiagnosticSink& sink);

}  // namespace lr
