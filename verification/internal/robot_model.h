#pragma once
// A robot (or tool) read from URDF: a tree of links with collision shapes, and the chain of
// moving joints from the root to a tip link. Eigen types: include only from verification/.

#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/overlays.h"
#include "verification/internal/mesh.h"

namespace lr::verification {

struct CollisionShape {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box
  double radius = 0;                               // cylinder, sphere
  double length = 0;                               // cylinder
  std::string mesh_file;                           // mesh: resolved canonical path
  /// Mesh: its triangles, `scale` applied (in the mesh file's frame, so X_LG still applies).
  std::shared_ptr<const TriangleMesh> mesh;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // geometry in its link
  /// Radius of a sphere around the link origin that contains the shape (for motion bounds); for a
  /// mesh, from its bounding box when it is loaded.
  double BoundingRadius() const;
};

struct Link {
  std::string name;
  std::vector<CollisionShape> shapes;
  int parent_joint = -1;
  std::uint32_t offset = 0;  // byte offset of its `<link>` in the URDF, for findings
};

struct Joint {
  enum class Type { kRevolute, kContinuous, kPrismatic, kFixed };
  std::string name;
  Type type = Type::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// SI. A continuous joint is unbounded: lower = -inf, upper = +inf; its velocity is the URDF
  /// `<limit velocity>` when it has one, else 1.0 (rad/s).
  double lower = 0, upper = 0, velocity = 0;
  int dof = -1;  // index in the configuration vector, -1 when not on the chain
  /// Position of a moving joint that is not a degree of freedom (UrdfOptions::open); for a mimic
  /// joint its value when the leader is at its fixed_value. Read positions with JointValue.
  double fixed_value = 0;
  /// `<mimic joint=…>`: this joint's value is `mimic_multiplier * leader + mimic_offset`; it is
  /// never a degree of freedom itself.
  int mimic = -1;
  double mimic_multiplier = 1, mimic_offset = 0;
  std::uint32_t offset = 0;  // byte offset of its `<joint>` in the URDF, for findings
  bool moving() const { return type != Type::kFixed; }
  bool bounded() const { return type != Type::kContinuous; }
};

/// A pair of links that never counts as colliding, as the robot's package declares it: an SRDF
/// `<disable_collisions>` or a drake `<drake:collision_filter_group>`.
struct FilteredPair {
  std::string link_a, link_b;
  std::string reason;  // the SRDF's `reason` ("Adjacent", "Never", …) or "drake group `wrist`"
  Span span;           // the element that declares it
};

/// An SRDF `<group_state>`: a named joint configuration (radians, metres).
struct NamedState {
  std::string name;
  std::vector<std::pair<std::string, double>> values;  // joint name -> value
  Span span;
};

struct RobotModel {
  std::string name;
  std::string file;
  std::vector<Link> links;
  std::vector<Joint> joints;  // in topological order: a parent before its children
  int root_link = 0;
  int tip_link = 0;
  std::vector<int> dof_joints;               // chain joints that move, root to tip
  FileId file_id = 0;                        // the URDF in the SourceManager
  std::vector<FilteredPair> filtered_pairs;  // SRDF and drake collision filters
  std::vector<NamedState> named_states;      // SRDF group states
  std::size_t dof() const { return dof_joints.size(); }
  int FindLink(std::string_view name) const;
  int FindJoint(std::string_view name) const;
  /// The value of joint `j` at configuration `q`: its degree of freedom, its leader's value for a
  /// mimic joint, else its fixed position.
  double JointValue(int j, const Eigen::VectorXd& q) const;
  /// Poses of every link in the robot's root frame for configuration `q`.
  std::vector<Eigen::Isometry3d> LinkPoses(const Eigen::VectorXd& q) const;
  /// True for two links joined directly by a joint (never counted as colliding).
  bool Adjacent(int a, int b) const;
};

struct UrdfOptions {
  /// The flange (`tip LINK` on the robot line). Empty: the chain ends at `mount_link` when a
  /// moving joint lies above it, else at the unique moving leaf: the child link of a moving joint
  /// with no moving joint below it (mimic joints count here: a mimic finger is a branch of its
  /// own). Several moving leaves are LR610 listing them. The chain's degrees of freedom are the
  /// moving joints from the root to the tip that are not mimic joints.
  std::string tip_link;
  Span tip_span;           // the `tip LINK` in the workcell; invalid: findings go to referenced_at
  std::string mount_link;  // where the tool is mounted (a hint for the chain, see tip_link)
  Span mount_span;         // the `mount LINK` in the workcell; invalid: referenced_at
  /// A MoveIt SRDF to read with the URDF (`srdf "…"`); empty for none.
  std::string srdf_path;
  Span srdf_referenced_at;
  /// Positions of the moving joints off the chain (a tool's fingers: `open (…)`), in URDF order
  /// of the moving joints that are off the chain and not mimic joints, in SI units. Empty (and
  /// open_span invalid): each such joint at its lower or upper limit, the combination that puts
  /// the centres of the moving links' collision geometry farthest apart (measured; see
  /// urdf_open.cc). Mimic joints follow their leaders; continuous joints off the chain sit at 0.
  std::vector<double> open;
  Span open_span;
  /// Folders meshes may come from besides the robot description's own tree and the package
  /// folders (the caller passes the model roots). See urdf_paths.cc for the rule.
  std::vector<std::string> allowed_dirs;
  /// `package://NAME/...` resolution (NAME -> folder, from `--package`), searched before the
  /// `ROS_PACKAGE_PATH` roots.
  std::vector<std::pair<std::string, std::string>> packages;
  /// A `.xacro` description is expanded by running `xacro`, which is stopped after this many
  /// seconds.
  double xacro_timeout_seconds = 10;
  /// false for tools: no joint is a degree of freedom, all sit at their fixed position.
  bool chain = true;
  /// In-memory texts (not owned; null: none): the URDF at `path` and the SRDF at `srdf_path` are
  /// read from an overlay that names them instead of from their files (an editor's unsaved
  /// buffer, a fuzzer's input), and need not exist on disk. Paths are matched as overlays.h
  /// says; mesh paths resolve against the overlay's path. Meshes are always read from their
  /// files, and a xacro text in memory is refused (xacro expands only files).
  const SourceOverlays* overlays = nullptr;
};

/// Reads a URDF (or a xacro file, expanded with `xacro` when it is on PATH), its drake collision
/// filter groups and the SRDF of `options.srdf_path`, from `options.overlays` when one names
/// them. Problems are LR610 findings at the line of
/// the URDF or SRDF (the files are added to `sources`) with a note at `referenced_at` (the
/// workcell's `urdf "…"`); links that have a visual or a mass but no collision geometry get one
/// LR617 note. nullopt when the robot is unusable; SRDF and filter-group problems leave it usable.
std::optional<RobotModel> LoadUrdf(const std::string& path, const UrdfOptions& options,
                                   SourceManager& sources, DiagnosticSink& sink,
                                   Span referenced_at);

/// The SRDF step of LoadUrdf alone, on a robot it loaded (an SRDF edited beside an unchanged
/// URDF): reads `options.srdf_path` (from `options.overlays` when one names it) and adds its
/// `disable_collisions` pairs to `model.filtered_pairs` and its `group_state`s to
/// `model.named_states`. Bad entries are LR610 findings at their SRDF line and left out.
void LoadSrdf(const UrdfOptions& options, SourceManager& sources, DiagnosticSink& sink,
              RobotModel& model);

}  // namespace lr::verification
