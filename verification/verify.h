#pragma once
/// `lightrocks verify`, the pose part: every taught pose the given models use is reachable,
/// collision-free and clear (LR601, LR602, LR607, LR608), every robot API interface the actions
/// use is bound (LR609), and the robot and tool descriptions are valid (LR610). The motions
/// (LR603–LR606) are checked on every path by the simulation (sim/). docs/verification.md gives
/// the semantics. Verification reads no analysis result: what the models ask of the workcell
/// comes in as `KinematicDemands` (sim/program_cell.h gathers it from the resolved program),
/// the workcell as its resolved value (frontend/workcell_value.h). No Eigen, FCL or OMPL here.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "frontend/diagnostic.h"
#include "verification/kinematic_cell.h"
#include "verification/verify_options.h"

namespace lr {

/// What the checked models ask of the workcell.
struct KinematicDemands {
  /// A taught pose a checked model names (`@pose`).
  struct PoseUse {
    std::string pose;
    Span span;  // the `@pose`
  };
  /// Every `@pose` of the checked models, by file (display path) and then source order.
  std::vector<PoseUse> poses;
  /// A robot API parameter of an action the checked models run.
  struct InterfaceUse {
    std::string interface;            // its simple name, `Arm`
    std::string qualified_interface;  // `robot.Arm`
    std::string parameter;
    std::string action;
    Span type_span;  // the parameter's type
  };
  /// By action (symbol order), then parameter order.
  std::vector<InterfaceUse> interfaces;
};

/// The verdict of one taught pose.
enum class PoseVerdict : std::uint8_t {
  kOk,
  kWarning,            // reachable and collision-free, with LR607 or LR608 at it
  kUnreachable,        // LR601: no IK solution
  kOutsideJointLimits,  // LR601: taught joints outside the limits
  kCollides,           // LR602
};

/// How the configuration of a pose row was found.
enum class PoseSource : std::uint8_t {
  kNone,             // not found (unreachable)
  kTaughtJoints,
  kSrdfGroupState,
  kIkNear,           // IK from the pose's `near (…)` joints (PoseRow::near)
  kIkFromHome,
  kIkFromZeroJoints,
};

struct PoseRow {
  std::string pose;
  PoseVerdict verdict = PoseVerdict::kOk;
  Joints q;  // the configuration, rad or m at full precision; empty when none was found
  PoseSource solved_from = PoseSource::kNone;
  Joints near;  // kIkNear: the joints IK started from
  double clearance = 0;    // m; NaN when it was not measured
  double penetration = 0;  // m, when the verdict is kCollides: how deep the pair overlaps
  /// The colliding pair (kCollides), else the closest pair; none when not measured.
  std::optional<std::pair<std::string, std::string>> closest;
  double worst_margin = 0;  // rad to the nearest joint limit
};

/// The kind of a motion: a joint-space or a Cartesian straight line to a taught pose, or a
/// compliant (relative) motion.
enum class MotionKind : std::uint8_t { kPtp, kLin, kCompliant };

/// Why a motion of the simulation was not checked.
enum class UncheckedReason : std::uint8_t {
  kStartUnknown,        // the configuration before it is not known
  kTargetUnusable,      // the target pose cannot be used (its finding is at the workcell)
  kTargetUnknown,       // the target is not known on this path
  kTargetInCollision,   // the target pose is in collision
  kTargetUnreachable,   // the target pose is unreachable
};

enum class MotionVerdict : std::uint8_t {
  kOk,
  kCollides,          // a compliant motion touches where the workcell allows no contact
  kStopped,           // a compliant motion ended early (MotionRow::stop_reason)
  kDetourFound,       // LR603: collides, a collision-free detour exists
  kNoPath,            // LR604: collides, no detour was found
  kSingular,          // LR605
  kLeavesWorkspace,   // LR605
  kNotChecked,        // MotionRow::unchecked says why
};

/// One motion checked on a simulated path (the first path that reached it).
struct MotionRow {
  std::string where;  // the action's instance path, `ScrewAssembly/first/pick/descend`
  std::string from;   // a pose name, `(joints)` or `?`
  std::string to;     // a pose name, `relative` or `?`
  MotionKind kind = MotionKind::kPtp;
  MotionVerdict verdict = MotionVerdict::kOk;
  std::string stop_reason;  // kStopped: "contact of `screw` with `fixture`", "the joint limits"
  UncheckedReason unchecked = UncheckedReason::kStartUnknown;  // kNotChecked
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

/// Bindings and taught poses the checked models demand of `cell` (motions and grasps are
/// checked along every path by the simulation, sim/simulation.h).
auto Verify(KinematicCell& cell, const KinematicDemands& demands, DiagnosticSink& sink)
    -> VerifyReport;

}  // namespace lr
