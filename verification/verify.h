#pragma once
/// `lightrocks verify`: every taught pose the given models use is reachable, collision-free and
/// clear (LR601, LR602, LR607, LR608), every motion between consecutive motion actions inside a
/// skill has a collision-free direct path or a planned detour (LR603, LR604, LR605), every robot
/// API interface the actions use is bound (LR609), and the robot and tool descriptions are valid
/// (LR610). VERIFICATION.md gives the semantics. No Eigen, FCL or OMPL in this header.

#include <string>
#include <vector>

#include "analysis/program.h"
#include "frontend/diagnostic.h"

namespace lr {

struct VerifyOptions {
  double min_clearance = 0.010;                 // m (LR607)
  double joint_limit_margin = 5 * 3.14159265358979323846 / 180;  // rad (LR608)
  double resolution = 0.002;                    // m between collision checks along a motion
  double plan_budget = 1.0;                     // s for OMPL per motion
  std::vector<std::pair<std::string, std::string>> packages;  // `package://` folders
};

struct PoseRow {
  std::string pose;
  std::string verdict;  // "ok", "unreachable", "collides", …
  std::string joints;   // degrees
  double clearance = 0;  // m
  std::string closest;   // "a – b"
  double worst_margin = 0;  // rad to the nearest joint limit
};

struct MotionRow {
  std::string skill, from, to, kind, verdict;
  std::size_t samples = 0;
  double duration = 0;  // s, from the joint velocity limits
};

struct VerifyReport {
  std::vector<PoseRow> poses;
  std::vector<MotionRow> motions;
  std::string method;  // how motions were checked, for the report
  bool world_built = false;
};

/// @param requested  which loaded files are checked (others are context)
auto Verify(const Program& program, const ModelSymbol& workcell,
            const std::vector<bool>& requested, SourceManager& sources, DiagnosticSink& sink,
            const VerifyOptions& options) -> VerifyReport;

/// The summary tables in Markdown-like text.
std::string RenderVerifyTables(const VerifyReport& report);

}  // namespace lr
