#pragma once
/// The tolerances of `lightrocks verify` and `lightrocks simulate` (docs/verification.md).

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace lr {

/// RRTConnect iterations of one detour search (`--plan-iterations`, docs/verification.md).
/// Every detour of the shipped models and tests takes at most 142 (17 for the shipped cells),
/// over 200 seeds each; a search that finds none costs about 1.5 ms per iteration with a
/// 7-joint arm, so an LR604 takes about as long as the 1 s the search once had.
inline constexpr std::size_t kDefaultPlanIterations = 1'000;

/// How collisions along a motion are checked (`--motions`, docs/verification.md): sampled so
/// that nothing moves more than the resolution between two checks, or certified by conservative
/// advancement on distances, which leaves no gap at all.
enum class MotionChecking { kSampled, kCertified };

struct VerifyOptions {
  double min_clearance = 0.010;                 // m (LR607)
  double joint_limit_margin = 5 * 3.14159265358979323846 / 180;  // rad (LR608)
  double resolution = 0.002;                    // m between collision checks along a motion
  MotionChecking motions = MotionChecking::kSampled;
  /// RRTConnect iterations per detour search (LR603/LR604): a count, so that the findings
  /// do not depend on the machine or its load.
  std::size_t plan_iterations = kDefaultPlanIterations;
  std::vector<std::pair<std::string, std::string>> packages;  // `package://` folders
  /// Model roots: meshes a robot description reaches by a relative path may lie inside them.
  std::vector<std::string> model_roots;
  /// Overlap up to this depth (m) is touching, not colliding (docs/verification.md).
  double contact_tolerance = 1e-4;
  /// A suction cup grasps the object whose surface its TCP touches within this distance (m).
  double suction_tolerance = 0.002;
  /// Threads that independent checks are spread over (`--jobs`): taught poses, detour
  /// searches, self-collision sampling. 0: every core (std::thread::hardware_concurrency, read
  /// once per process); 1: everything on the calling thread. Findings do not depend on it.
  std::size_t jobs = 0;
};

}  // namespace lr
