#include "verification/internal/workcell_world.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <set>

#include "verification/internal/urdf_loader.h"

namespace lr::verification {
namespace {

// The numbers of one workcell item, in SI units (analysis evaluated them). A value that is no
// finite number (`1e308 m * 10`, `inf - inf`), and a size that is not positive, is LR610 at it
// and makes `ok` false: the item is left out (FCL and the IK must never see such a number). A
// value without a constant value is a finding of `check` and 0 here.
struct Numbers {
  DiagnosticSink& sink;
  bool ok = true;

  double Value(const WorkcellNumber& number, const std::string& what) {
    if (std::isfinite(number.si)) return number.si;
    sink.Report(Code::LR610, number.span, what + " is not a finite number");
    ok = false;
    return 0;
  }
  // Box sizes, radii, lengths (m) and mesh scales (no unit).
  double Size(const WorkcellNumber& number, const std::string& what, bool metres = true) {
    const double value = Value(number, what);
    if (value > 0 || !ok) return value;
    char text[64];
    std::snprintf(text, sizeof text, "%g%s", value, metres ? " m" : "");
    sink.Report(Code::LR610, number.span, what + " is " + text + "; it must be positive");
    ok = false;
    return value;
  }
  Eigen::Vector3d Vec(const WorkcellVector& v, const std::string& what,
                      const std::array<const char*, 3>& axes = {"x", "y", "z"}) {
    const double x = Value(v.x, std::string(axes[0]) + " of " + what);
    const double y = Value(v.y, std::string(axes[1]) + " of " + what);
    const double z = Value(v.z, std::string(axes[2]) + " of " + what);
    return Eigen::Vector3d(x, y, z);
  }
  // `at (…) rpy (…)`; no `at`: a rotation only.
  Eigen::Isometry3d Place(const WorkcellPlacement& place, const std::string& what) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    if (place.at) X.translation() = Vec(*place.at, "the position of " + what);
    if (place.rpy) {
      const Eigen::Vector3d angles =
          Vec(*place.rpy, "the orientation of " + what, {"the roll", "the pitch", "the yaw"});
      X.linear() = RotationFromRpy(angles.x(), angles.y(), angles.z());
    }
    return X;
  }
  // "joint value 2 of pose `p`"
  std::vector<double> Values(const std::vector<WorkcellNumber>& numbers, const std::string& value,
                             const std::string& what) {
    std::vector<double> values;
    for (std::size_t i = 0; i < numbers.size(); ++i) {
      values.push_back(Value(numbers[i], value + " " + std::to_string(i + 1) + " of " + what));
    }
    return values;
  }
};

Eigen::VectorXd VectorOf(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

// `allow A with B;` as pairs of collision bodies: a robot or tool name stands for all its links.
std::set<std::pair<std::string, std::string>> AllowedPairs(const WorkcellValue& workcell,
                                                           const Cell& cell,
                                                           const std::vector<WorldBody>& bodies,
                                                           DiagnosticSink& sink) {
  std::map<std::string, std::vector<std::string>> members;  // name -> collision bodies
  std::vector<std::string> names;
  auto add = [&](const std::string& name, const std::string& member) {
    members[name].push_back(member);
  };
  for (const RobotModel* model : {cell.robot ? &*cell.robot : nullptr, cell.tool ? &*cell.tool : nullptr}) {
    if (model == nullptr) continue;
    const std::string& device = model == &*cell.robot ? cell.robot_name : cell.tool_name;
    for (const Link& link : model->links) {
      add(link.name, link.name);
      add(device, link.name);
    }
  }
  for (const WorldBody& body : bodies) add(body.name, body.name);
  for (const auto& [name, list] : members) names.push_back(name);
  std::set<std::pair<std::string, std::string>> pairs;
  for (const WorkcellAllow& allow : workcell.allows) {
    bool known = true;
    for (const WorkcellName* name : {&allow.first, &allow.second}) {
      if (members.contains(name->name)) continue;
      known = false;
      Diagnostic& d = sink.Report(Code::LR105, name->span,
                                  "`" + name->name + "` is no link of the robot or the tool "
                                  "and no obstacle or object of workcell `" +
                                      workcell.name.name + "`");
      if (const std::string close = detail::ClosestName(name->name, names); !close.empty()) {
        d.help = "did you mean `" + close + "`?";
      }
    }
    if (!known) continue;
    for (const std::string& a : members[allow.first.name]) {
      for (const std::string& b : members[allow.second.name]) {
        if (a != b) pairs.insert({a, b});
      }
    }
  }
  return pairs;
}

// The collision shape of one obstacle or object, placed in the world; nullopt with LR610 when
// a value cannot be used or its mesh cannot be read.
std::optional<CollisionShape> ShapeOf(const WorkcellBody& body, DiagnosticSink& sink) {
  CollisionShape shape;
  const std::string what = "`" + body.name.name + "`";
  Numbers numbers{sink};
  shape.X_LG = numbers.Place(body.place, what);
  const WorkcellShape& item = body.shape;
  switch (item.kind) {
    case WorkcellShape::Kind::kBox: {
      const WorkcellVector size = item.size.value_or(WorkcellVector{});
      shape.kind = CollisionShape::Kind::kBox;
      shape.size = Eigen::Vector3d(numbers.Size(size.x, "the size x of " + what),
                                   numbers.Size(size.y, "the size y of " + what),
                                   numbers.Size(size.z, "the size z of " + what));
      break;
    }
    case WorkcellShape::Kind::kCylinder:
      shape.kind = CollisionShape::Kind::kCylinder;
      shape.radius = numbers.Size(item.radius, "the radius of " + what);
      shape.length = numbers.Size(item.length, "the length of " + what);
      break;
    case WorkcellShape::Kind::kSphere:
      shape.kind = CollisionShape::Kind::kSphere;
      shape.radius = numbers.Size(item.radius, "the radius of " + what);
      break;
    case WorkcellShape::Kind::kMesh: {
      shape.kind = CollisionShape::Kind::kMesh;
      const double scale = item.scale ? numbers.Size(*item.scale, "the scale of " + what, false) : 1;
      if (!numbers.ok) break;
      shape.scale = Eigen::Vector3d::Constant(scale);
      const MeshLoad load = LoadMesh(item.mesh.path, shape.scale);
      if (!load.mesh) {
        sink.Report(Code::LR610, item.mesh.span,
                    "mesh `" + item.mesh.written + "` of `" + body.name.name + "` (relative to "
                    "the workcell): " + load.problem);
        return std::nullopt;
      }
      shape.mesh_file = item.mesh.path;
      shape.mesh = load.mesh;
      break;
    }
  }
  if (!numbers.ok) return std::nullopt;  // LR610 at the value
  return shape;
}

}  // namespace

void AddNamedStates(Cell& cell) {
  if (!cell.robot) return;
  const RobotModel& robot = *cell.robot;
  for (const NamedState& state : robot.named_states) {
    if (cell.pose_ids.contains(state.name)) continue;
    TaughtPose taught;
    taught.name = state.name;
    taught.span = state.span;
    taught.joints = true;
    taught.from_srdf = true;
    taught.q = cell.home;
    for (const auto& [joint_name, value] : state.values) {
      const int joint = robot.FindJoint(joint_name);
      if (joint >= 0 && robot.joints[joint].dof >= 0) taught.q[robot.joints[joint].dof] = value;
    }
    cell.pose_ids.emplace(taught.name, PoseId{static_cast<std::uint32_t>(cell.poses.size())});
    cell.poses.push_back(std::move(taught));
  }
  const TaughtPose* home = cell.Find("home");
  if (!cell.has_home && home != nullptr && home->from_srdf) {
    cell.home = home->q;  // an SRDF group state
    cell.has_home = true;
  }
}

namespace {

// The workcell's obstacles and objects as bodies of the collision world, by BodyId; the ones
// left out have their LR610.
std::vector<WorldBody> Bodies(const WorkcellValue& workcell, Cell& cell, DiagnosticSink& sink) {
  std::vector<WorldBody> bodies;
  for (const WorkcellBody& item : workcell.bodies) {
    std::optional<CollisionShape> shape = ShapeOf(item, sink);
    cell.shapes.push_back(shape);
    if (!shape) {
      cell.left_out.insert(item.name.name);
      continue;
    }
    WorldBody body;
    body.name = item.name.name;
    body.movable = item.movable;
    body.shape = std::move(*shape);
    if (body.movable) cell.objects.push_back({body.name, body.shape.X_LG});
    bodies.push_back(std::move(body));
  }
  for (const WorkcellBinding& bind : workcell.bindings) {
    cell.binds[bind.interface] = bind.device_name;
    cell.binds[bind.interface_simple] = bind.device_name;
    cell.bind_spans[bind.interface_simple] = bind.span;
  }
  return bodies;
}

// The robot (and its tool) from their descriptions, false when nothing can be verified (with
// LR610 at the reason).
bool LoadRobot(const WorkcellValue& workcell, Cell& cell, SourceManager& sources,
               DiagnosticSink& sink, const VerifyOptions& options) {
  if (!workcell.robot) {
    sink.Report(Code::LR610, workcell.name.span,
                "workcell `" + workcell.name.name + "` has no `robot`; nothing can be verified");
    return false;
  }
  const WorkcellRobot& robot = *workcell.robot;
  const std::optional<WorkcellTool>& tool = workcell.tool;
  UrdfOptions robot_options;
  robot_options.packages = options.packages;
  robot_options.allowed_dirs = options.model_roots;
  if (robot.tip) {
    robot_options.tip_link = robot.tip->name;
    robot_options.tip_span = robot.tip->span;
  }
  if (tool) {
    robot_options.mount_link = tool->mount.name;
    robot_options.mount_span = tool->mount.span;
  }
  if (robot.srdf) {
    robot_options.srdf_path = robot.srdf->path;
    robot_options.srdf_referenced_at = robot.srdf->span;
  }
  cell.robot_name = robot.name.name;
  cell.robot = LoadUrdf(robot.urdf.path, robot_options, sources, sink, robot.urdf.span);
  if (!cell.robot) return false;
  if (cell.robot->dof() == 0) {
    // Nothing moves: no pose can be reached and no motion made (and IK has nothing to vary).
    sink.Report(Code::LR610, robot.urdf.span,
                "robot `" + cell.robot->name + "` has no moving joints on its chain to `" +
                    cell.robot->links[cell.robot->tip_link].name +
                    "`; a robot that cannot move cannot be verified");
    return false;
  }
  return true;
}

// The workcell's taught poses, by PoseId (WorkcellValue::poses order).
void AddTaughtPoses(const WorkcellValue& workcell, Cell& cell, DiagnosticSink& sink) {
  const std::size_t dof = cell.robot->dof();
  auto joint_count_matches = [&](std::size_t count, Span span, const std::string& what) {
    if (count == dof) return true;
    sink.Report(Code::LR610, span,
                what + " has " + std::to_string(count) + " joint values; robot `" +
                    cell.robot->name + "` has " + std::to_string(dof) + " moving joints");
    return false;
  };
  for (const WorkcellPose& pose : workcell.poses) {
    TaughtPose taught;
    taught.name = pose.name.name;
    taught.span = pose.span;
    taught.joints = pose.joints;
    const std::string what = "pose `" + pose.name.name + "`";
    Numbers numbers{sink};
    if (pose.joints) {
      taught.q = VectorOf(numbers.Values(pose.q, "joint value", what));
      const bool fits = joint_count_matches(pose.q.size(), pose.joints_span, what);
      taught.usable = numbers.ok && fits;  // else LR610 at the pose
    } else {
      taught.X_WT = numbers.Place(pose.X_WT, what);
      taught.usable = numbers.ok;
      // A `near` that does not fit is LR610 and left out: IK starts where the robot comes from.
      Numbers near{sink};
      const std::vector<double> values =
          taught.usable ? near.Values(pose.near, "`near` value", what) : std::vector<double>{};
      if (taught.usable && !pose.near.empty() && near.ok &&
          joint_count_matches(pose.near.size(), pose.near_span, "`near` of " + what)) {
        taught.near = VectorOf(values);
      }
    }
    taught.failed = !taught.usable;
    const PoseId id{static_cast<std::uint32_t>(cell.poses.size())};
    cell.pose_ids.emplace(taught.name, id);
    if (taught.usable && taught.name == "home") {
      if (taught.joints) {
        cell.home = taught.q;
        cell.has_home = true;
      } else {
        cell.cartesian_home = id;
      }
    }
    cell.poses.push_back(std::move(taught));
  }
  if (!cell.has_home) cell.home = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof));
}

}  // namespace

std::unique_ptr<Cell> BuildCell(const WorkcellValue& workcell, SourceManager& sources,
                                DiagnosticSink& sink, const VerifyOptions& options) {
  auto cell = std::make_unique<Cell>();
  cell->workcell = workcell;
  std::vector<WorldBody> bodies = Bodies(workcell, *cell, sink);
  if (!LoadRobot(workcell, *cell, sources, sink, options)) return cell;
  const WorkcellRobot& robot = *workcell.robot;
  const std::optional<WorkcellTool>& tool = workcell.tool;
  Numbers placement{sink};
  const Eigen::Isometry3d X_WB = placement.Place(robot.base, "robot `" + robot.name.name + "`");
  Eigen::Isometry3d X_ET = Eigen::Isometry3d::Identity();
  if (tool) {
    const std::string what = "tool `" + tool->name.name + "`";
    X_ET = placement.Place(tool->tcp, "the TCP of " + what);
    cell->X_MTool = placement.Place(tool->on_mount, what + " on its mount link");
  }
  if (!placement.ok) return cell;  // LR610 at the value: nothing can be placed
  cell->mount_link = cell->robot->tip_link;
  if (tool) {
    cell->mount_link = cell->robot->FindLink(tool->mount.name);
    if (cell->mount_link < 0) return cell;  // LR610 from LoadUrdf, with the robot's links
    cell->tool_name = tool->name.name;
    UrdfOptions tool_options;
    tool_options.packages = options.packages;
    tool_options.allowed_dirs = options.model_roots;
    tool_options.chain = false;  // a tool is rigid during verification: fingers open
    Numbers open{sink};
    tool_options.open = open.Values(tool->open, "`open` value", "tool `" + tool->name.name + "`");
    if (!open.ok) return cell;  // LR610 at the value
    tool_options.open_span = tool->open_span;
    cell->tool = LoadUrdf(tool->urdf.path, tool_options, sources, sink, tool->urdf.span);
    cell->suction = tool->suction;
  }
  cell->kinematics = std::make_unique<Kinematics>(*cell->robot, X_WB, X_ET, cell->mount_link);
  CollisionFilters filters;
  filters.allowed = AllowedPairs(workcell, *cell, bodies, sink);
  filters.contact_tolerance = options.contact_tolerance;
  filters.suction = cell->suction;
  filters.suction_tolerance = options.suction_tolerance;
  cell->world = std::make_unique<CollisionWorld>(*cell->robot, X_WB,
                                                 cell->tool ? &*cell->tool : nullptr,
                                                 cell->mount_link, std::move(bodies),
                                                 cell->X_MTool, std::move(filters));
  std::set<std::pair<std::string, std::string>> contacts;
  for (const WorkcellContact& contact : workcell.contacts) {
    contacts.insert({contact.first.name, contact.second.name});
  }
  cell->world->SetAllowedContacts(contacts);
  AddTaughtPoses(workcell, *cell, sink);
  return cell;
}

}  // namespace lr::verification
