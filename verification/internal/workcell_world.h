#pragma once
// A resolved workcell (frontend/workcell_value.h) turned into a robot, a tool, a collision
// world and taught poses.

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "frontend/workcell_value.h"
#include "verification/internal/collision_world.h"
#include "verification/internal/kinematics.h"
#include "verification/verify.h"

namespace lr::verification {

struct TaughtPose {
  std::string name;
  Span span;  // the `pose` item in the workcell, or the SRDF `<group_state>`
  bool joints = false;
  bool from_srdf = false;    // an SRDF group state
  /// False when its values cannot be used (LR610 at it: a joint count that does not fit the
  /// robot, a value that is no finite number): no motion reaches it.
  bool usable = true;
  /// True when it is taught but cannot be used, with its finding at the workcell: the LR610 of a
  /// pose that is not `usable`, or LR601 for a Cartesian `home` without IK solution. Motions to
  /// it are not checked (LR618 names them); without a usable `home` runs start in no known
  /// configuration, and there is no LR611.
  bool failed = false;
  Eigen::VectorXd q;         // joint pose
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  // Cartesian pose
  std::optional<Eigen::VectorXd> near;  // `near (…)`: IK takes the solution closest to these
};

struct Cell {
  WorkcellValue workcell;  // what the world was built from
  std::optional<RobotModel> robot;
  std::optional<RobotModel> tool;
  std::string robot_name, tool_name;
  int mount_link = -1;  // robot link the tool (and so the TCP) is on
  Eigen::Isometry3d X_MTool = Eigen::Isometry3d::Identity();  // tool root in the mount link
  bool suction = false;
  /// Shared with the cell's workers (KinematicCell, `--jobs`): its queries are const.
  std::shared_ptr<const Kinematics> kinematics;
  std::unique_ptr<CollisionWorld> world;
  /// By PoseId: the workcell's poses in its order (WorkcellValue::poses), then the SRDF group
  /// states no workcell pose shadows.
  std::vector<TaughtPose> poses;
  std::map<std::string, PoseId, std::less<>> pose_ids;
  /// Obstacles and objects of the workcell left out of the world, each with its LR610 (a mesh
  /// that cannot be read, a value that is no finite number, a size that is not positive).
  std::set<std::string> left_out;
  /// The collision shape of every body in the world, by BodyId (none: left out).
  std::vector<std::optional<CollisionShape>> shapes;
  /// The movable objects in workcell order, where the workcell places them.
  std::vector<std::pair<std::string, Eigen::Isometry3d>> objects;
  std::map<std::string, std::string> binds;  // interface (simple and qualified) -> device
  std::map<std::string, Span> bind_spans;
  Eigen::VectorXd home;
  bool has_home = false;
  /// A Cartesian `home`, to be solved by IK once the cell is built (KinematicCell::Build).
  std::optional<PoseId> cartesian_home;
  /// `home` is a Cartesian pose, solved once by IK from zero joints (or its `near`): `home` holds
  /// that solution, the configuration every run starts in.
  bool home_solved = false;

  const TaughtPose* Find(std::string_view name) const {
    auto it = pose_ids.find(name);
    return it == pose_ids.end() ? nullptr : &poses[IndexOf(it->second)];
  }
};

/// Builds the cell; problems with files and values are LR610 findings. `world` is null when the
/// robot could not be read. A Cartesian `home` is left to the caller (`cartesian_home`).
std::unique_ptr<Cell> BuildCell(const WorkcellValue& workcell, SourceManager& sources,
                                DiagnosticSink& sink, const VerifyOptions& options);

/// Once `home` is known (a Cartesian one solved): the SRDF group states as taught joint poses
/// after the workcell's (a workcell pose of the same name wins, also one that is not usable);
/// joints a state does not name keep the `home` values. An SRDF `home` is where runs start when
/// the workcell teaches none.
void AddNamedStates(Cell& cell);

}  // namespace lr::verification
