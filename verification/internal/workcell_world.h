#pragma once
// A workcell model turned into a robot, a tool, a collision world and taught poses.

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "frontend/ast.h"
#include "verification/internal/collision_world.h"
#include "verification/internal/kinematics.h"
#include "verification/verify.h"

namespace lr::verification {

struct TaughtPose {
  std::string name;
  Span span;  // the `pose` item in the workcell, or the SRDF `<group_state>`
  bool joints = false;
  bool from_srdf = false;    // an SRDF group state
  Eigen::VectorXd q;         // joint pose
  Eigen::Isometry3d X_WT;    // Cartesian pose
  std::optional<Eigen::VectorXd> near;  // `near (…)`: IK takes the solution closest to these
};

struct Cell {
  const ast::Workcell* ast = nullptr;
  std::optional<RobotModel> robot;
  std::optional<RobotModel> tool;
  std::string robot_name, tool_name;
  int mount_link = -1;  // robot link the tool (and so the TCP) is on
  Eigen::Isometry3d X_MTool = Eigen::Isometry3d::Identity();  // tool root in the mount link
  bool suction = false;
  std::unique_ptr<Kinematics> kinematics;
  std::unique_ptr<CollisionWorld> world;
  std::map<std::string, TaughtPose> poses;
  /// Obstacles and objects of the workcell left out of the world, each with its LR610 (a mesh
  /// that cannot be read, a value that is no finite number, a size that is not positive).
  std::set<std::string> left_out;
  /// The movable objects in workcell order, where the workcell places them.
  std::vector<std::pair<std::string, Eigen::Isometry3d>> objects;
  std::map<std::string, std::string> binds;  // interface (simple and qualified) -> device
  std::map<std::string, Span> bind_spans;
  Eigen::VectorXd home;
  bool has_home = false;
  /// `home` is a Cartesian pose, solved once by IK from zero joints (or its `near`): `home` holds
  /// that solution, the configuration every run starts in.
  bool home_solved = false;
  /// Poses the workcell teaches that cannot be used, each with its finding at the workcell:
  /// LR610 (a joint count that does not fit the robot, a value that is no finite number; such a
  /// pose is not in `poses`) or LR601 (a Cartesian `home` without IK solution). Motions to them
  /// are not checked (LR618 names them); without a usable `home` runs start in no known
  /// configuration, and there is no LR611.
  std::set<std::string> failed_poses;
};

/// Builds the cell; problems with files are LR610 findings. `world` is null when the robot
/// could not be read.
std::unique_ptr<Cell> BuildCell(const ast::Workcell& workcell, const std::string& workcell_path,
                                SourceManager& sources, DiagnosticSink& sink,
                                const VerifyOptions& options);

/// The value of a constant expression in SI units (workcell values), or nullopt.
std::optional<double> Evaluate(const ast::Expr* expr);

}  // namespace lr::verification
