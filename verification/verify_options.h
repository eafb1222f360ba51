#pragma once
/// The tolerances of `lightrocks verify` and `lightrocks simulate` (VERIFICATION.md).

#include <string>
#include <utility>
#include <vector>

namespace lr {

struct VerifyOptions {
  double min_clearance = 0.010;                 // m (LR607)
  double joint_limit_margin = 5 * 3.14159265358979323846 / 180;  // rad (LR608)
  double resolution = 0.002;                    // m between collision checks along a motion
  double plan_budget = 1.0;                     // s for OMPL per motion
  std::vector<std::pair<std::string, std::string>> packages;  // `package://` folders
  /// Model roots: meshes a robot description reaches by a relative path may lie inside them.
  std::vector<std::string> model_roots;
  /// Overlap up to this depth (m) is touching, not colliding (docs/verification.md).
  double contact_tolerance = 1e-4;
  /// A suction cup grasps the object whose surface its TCP touches within this distance (m).
  double suction_tolerance = 0.002;
};

}  // namespace lr
