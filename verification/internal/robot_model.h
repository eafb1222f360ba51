#pragma once
// A robot (or tool) read from URDF: a tree of links with collision shapes, and the chain of
// moving joints from the root to a tip link. Eigen types: include only from verification/.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "frontend/diagnostic.h"

namespace lr::verification {

struct CollisionShape {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box
  double radius = 0;                               // cylinder, sphere
  double length = 0;                               // cylinder
  std::string mesh_file;                           // mesh: resolved path
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // geometry in its link
  /// Radius of a sphere around the link origin that contains the shape (for motion bounds).
  double BoundingRadius() const;
};

struct Link {
  std::string name;
  std::vector<CollisionShape> shapes;
  int parent_joint = -1;
};

struct Joint {
  enum class Type { kRevolute, kContinuous, kPrismatic, kFixed };
  std::string name;
  Type type = Type::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = 0, upper = 0, velocity = 0;  // SI
  int dof = -1;           // index in the configuration vector, -1 when not on the chain
  double fixed_value = 0;  // position of a moving joint that is not on the chain
};

struct RobotModel {
  std::string name;
  std::string file;
  std::vector<Link> links;
  std::vector<Joint> joints;       // in topological order: a parent before its children
  int root_link = 0;
  int tip_link = 0;
  std::vector<int> dof_joints;     // chain joints that move, root to tip
  std::size_t dof() const { return dof_joints.size(); }
  int FindLink(std::string_view name) const;
  /// Poses of every link in the robot's root frame for configuration `q`.
  std::vector<Eigen::Isometry3d> LinkPoses(const Eigen::VectorXd& q) const;
  /// True for two links joined directly by a joint (never counted as colliding).
  bool Adjacent(int a, int b) const;
};

struct UrdfOptions {
  std::string tip_link;  // empty: the deepest link of the longest chain
  /// Folders meshes may come from (the URDF's own folder is always allowed).
  std::vector<std::string> allowed_dirs;
  /// `package://NAME/...` resolution.
  std::vector<std::pair<std::string, std::string>> packages;
  /// Moving joints off the chain (gripper fingers) sit at their upper limit (open).
  bool off_chain_at_upper = true;
  /// false for tools: no joint is a degree of freedom, all sit at their fixed position.
  bool chain = true;
};

/// Reads a URDF. Problems are LR610 findings at the URDF line (the file is added to `sources`);
/// `referenced_at` (the workcell's `urdf "…"`) gets a note. nullopt when unusable.
std::optional<RobotModel> LoadUrdf(const std::string& path, const UrdfOptions& options,
                                   SourceManager& sources, DiagnosticSink& sink,
                                   Span referenced_at);

}  // namespace lr::verification
