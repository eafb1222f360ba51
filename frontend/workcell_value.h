#pragma once
/// A workcell model resolved once into plain data: its robot, tool, obstacles and objects,
/// taught poses, bindings, `allow` and `contact` pairs, every number evaluated into SI units
/// (m, rad; a mesh scale has none) beside the span it is written at, and taught poses and bodies
/// reached by handle. Analysis fills it (analysis/resolve_workcell.cc, `Program::workcells`);
/// verification builds its robot and collision world from it, the simulation and the reports
/// read it, and none of them evaluates the workcell's syntax tree again.
///
/// Pure data, no logic: it lives in frontend/ because both analysis, which fills it, and
/// verification, which may use frontend only, read it (docs/decisions.md,
/// "The workcell as a typed value").

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "frontend/source.h"

namespace lr {

/// A taught pose: an index into `WorkcellValue::poses`. The kinematic cell keeps the index
/// (verification/kinematic_cell.h) and appends the SRDF group states after the workcell's poses.
enum class PoseId : std::uint32_t {};
/// An obstacle or object: an index into `WorkcellValue::bodies`.
enum class BodyId : std::uint32_t {};

inline std::size_t IndexOf(PoseId id) { return static_cast<std::size_t>(id); }
inline std::size_t IndexOf(BodyId id) { return static_cast<std::size_t>(id); }

/// One number in SI units. An expression without a constant value (a finding of `check`) is 0;
/// one that is no finite number (`1e308 m * 10`) stays as computed, and verification reports it
/// (LR610) where it is written.
struct WorkcellNumber {
  double si = 0;
  Span span;  // the expression; invalid when the model gives none
};

/// Three numbers: a position or a size (m), or roll, pitch and yaw (rad).
struct WorkcellVector {
  WorkcellNumber x, y, z;
};

/// `at (…) rpy (…)`; either part may be missing (no `at`: the origin, no `rpy`: no rotation).
struct WorkcellPlacement {
  std::optional<WorkcellVector> at;   // m
  std::optional<WorkcellVector> rpy;  // rad, applied as roll about x, pitch about y, yaw about z
};

/// A name as written (a device, body or URDF link), with its span.
struct WorkcellName {
  std::string name;
  Span span;
};

/// A file the workcell names, relative to the workcell's folder.
struct WorkcellFile {
  std::string written;  // as in the model, `"lbr.urdf"`'s value
  std::string path;     // the workcell's folder joined with it: what is opened
  Span span;            // the reference in the model (for LR610)
};

/// `robot NAME urdf "…" [srdf "…"] [tip LINK] at (…) [rpy (…)];`
struct WorkcellRobot {
  WorkcellName name;
  WorkcellFile urdf;
  std::optional<WorkcellFile> srdf;
  std::optional<WorkcellName> tip;  // the flange link
  WorkcellPlacement base;           // the robot's base in the world (`at` always given)
};

/// `tool NAME urdf "…" on LINK [at (…)] [rpy (…)] tcp (…) [rpy (…)] [open (…)] [suction];`
struct WorkcellTool {
  WorkcellName name;
  WorkcellFile urdf;
  WorkcellName mount;               // the robot link it is mounted on
  WorkcellPlacement on_mount;       // the tool's root in the mount link's frame
  WorkcellPlacement tcp;            // the TCP in the mount link's frame (`at` always given)
  std::vector<WorkcellNumber> open;  // the tool's moving joints, URDF order (rad or m)
  Span open_span;
  bool suction = false;             // a vacuum gripper
};

/// The geometry of an obstacle or object in its own frame.
struct WorkcellShape {
  enum class Kind : std::uint8_t { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  std::optional<WorkcellVector> size;   // box, m
  WorkcellNumber radius;                // cylinder, sphere, m
  WorkcellNumber length;                // cylinder, m
  WorkcellFile mesh;                    // mesh
  std::optional<WorkcellNumber> scale;  // mesh, no unit; none: 1
};

/// `obstacle …` (fixed) or `object …` (movable: it can be grasped and carried).
struct WorkcellBody {
  WorkcellName name;
  bool movable = false;
  WorkcellShape shape;
  WorkcellPlacement place;  // in the world (`at` always given)
};

/// `pose NAME joints (…);` or `pose NAME at (…) [rpy (…)] [near (…)];`
struct WorkcellPose {
  WorkcellName name;
  Span span;  // the whole `pose` item
  bool joints = false;
  std::vector<WorkcellNumber> q;  // joint pose: rad (revolute) or m (prismatic), URDF order
  Span joints_span;
  WorkcellPlacement X_WT;           // Cartesian pose: the TCP in the world
  std::vector<WorkcellNumber> near;  // Cartesian pose: the IK branch, closest to these joints
  Span near_span;
};

/// Which device of the workcell a binding names.
enum class WorkcellDevice : std::uint8_t { kRobot, kTool, kNone /* LR609, reported by check */ };

/// `bind INTERFACE -> DEVICE;`
struct WorkcellBinding {
  std::string interface;         // as written, possibly qualified: `robot.Arm`
  std::string interface_simple;  // its last part: `Arm`
  WorkcellDevice device = WorkcellDevice::kNone;
  std::string device_name;       // as written
  Span span;                     // the whole `bind` item
};

/// `allow A with B;`: link, device, obstacle or object names; links are known only once the
/// robot description is read, so verification resolves them (LR105 there).
struct WorkcellAllow {
  WorkcellName first, second;
};

/// `contact A with B;`: two bodies that may touch in compliant motions.
struct WorkcellContact {
  WorkcellName first, second;                    // as written
  std::optional<BodyId> first_body, second_body;  // when they name an obstacle or object
};

struct WorkcellValue {
  WorkcellName name;
  std::string path;  // the workcell file as loaded (its display path)
  std::optional<WorkcellRobot> robot;  // the last `robot` item; none: nothing can be verified
  std::optional<WorkcellTool> tool;    // the last `tool` item
  std::vector<WorkcellBody> bodies;    // by BodyId, in model order
  /// By PoseId, in model order; a second pose of one name (LR102) is left out: the first counts.
  std::vector<WorkcellPose> poses;
  std::vector<WorkcellBinding> bindings;  // in model order; a later one of an interface wins
  std::vector<WorkcellAllow> allows;
  std::vector<WorkcellContact> contacts;

  const WorkcellBody& body(BodyId id) const { return bodies[IndexOf(id)]; }
  const WorkcellPose& pose(PoseId id) const { return poses[IndexOf(id)]; }
};

}  // namespace lr
