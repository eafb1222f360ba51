#pragma once
// A workcell model turned into a robot, a tool, a collision world and taught poses.

#include <map>
#include <memory>
#include <optional>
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
  /// The movable objects in workcell order, where the workcell places them.
  std::vector<std::pair<std::string, Eigen::Isometry3d>> objects;
  std::map<std::string, std::string> binds;  // interface (simple and qualified) -> device
  std::map<std::string, Span> bind_spans;
  Eigen::VectorXd home;
  bool has_home = false;
};

/// Builds the cell; problems with files are LR610 findings. `world` is null when the robot
/// could not be read.
std::unique_ptr<Cell> BuildCell(const ast::Workcell& workcell, const std::string& workcell_path,
                                SourceManager& sources, DiagnosticSink& sink,
                                const VerifyOptions& options);

/// The value of a constant expression in SI units (workcell values), or nullopt.
std::optional<double> Evaluate(const ast::Expr* expr);

}  // namespace lr::verification
