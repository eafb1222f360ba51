#pragma once
/// `lightrocks verify`, the pose part: every taught pose the given models use is reachable,
/// collision-free and clear (LR601, LR602, LR607, LR608), every robot API interface the actions
/// use is bound (LR609), and the robot and tool descriptions are valid (LR610). The motions
/// (LR603–LR606) are checked on every path by the simulation (sim/). docs/verification.md gives
/// the semantics. No Eigen, FCL or OMPL in this header.

#include <string>
#include <vector>

#include "analysis/program.h"
#include "frontend/diagnostic.h"
#include "verification/kinematic_cell.h"
#include "verification/verify_options.h"

namespace lr {

struct PoseRow {
  std::string pose;
  std::string verdict;  // "ok", "unreachable", "collides", …
  std::string joints;   // degrees, for text tables (0.1°)
  Joints q;             // the configuration, rad or m at full precision (JSON, re-teaching)
  /// How the configuration was found: "taught joints", "IK from `home`", "IK near (…)".
  std::string solved_from;
  double clearance = 0;    // m; NaN when it was not measured
  double penetration = 0;  // m, when the verdict is "collides": how deep the pair overlaps
  std::string closest;     // "a – b"
  double worst_margin = 0;  // rad to the nearest joint limit
};

/// One motion checked on a simulated path (the first path that reached it).
struct MotionRow {
  std::string where;  // the action's instance path, `ScrewAssembly/first/pick/descend`
  std::string from, to, kind, verdict;
  std::string held;   // the object the tool holds during the motion
  std::size_t samples = 0;
  double duration = 0;  // s
  double seconds_checked = 0;  // s of wall time the check took
};

struct VerifyReport {
  std::vector<PoseRow> poses;
  std::vector<MotionRow> motions;
  std::string method;  // how motions were checked, for the report
  bool world_built = false;
};

/// Bindings and taught poses of the requested models in `cell` (motions and grasps are checked
/// along every path by the simulation, sim/simulation.h).
/// @param requested  which loaded files are checked (others are context)
auto Verify(const Program& program, KinematicCell& cell, const std::vector<bool>& requested,
            DiagnosticSink& sink) -> VerifyReport;

/// Builds the cell of workcell model `workcell` (LR610 findings into `sink`).
std::unique_ptr<KinematicCell> BuildKinematicCell(const Program& program,
                                                  const ModelSymbol& workcell,
                                                  SourceManager& sources, DiagnosticSink& sink,
                                                  const VerifyOptions& options);

/// The summary tables in Markdown-like text.
std::string RenderVerifyTables(const VerifyReport& report);

}  // namespace lr
