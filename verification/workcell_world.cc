#include "verification/internal/workcell_world.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "analysis/constant.h"
#include "verification/internal/urdf_loader.h"

namespace lr::verification {

std::optional<double> Evaluate(const ast::Expr* expr) { return ConstantValue(expr); }

namespace {

namespace fs = std::filesystem;

// The numbers of one workcell item, in SI units. A value that is no finite number (`1e308 m *
// 10`, `inf - inf`), and a size that is not positive, is LR610 at it and makes `ok` false: the
// item is left out (FCL and the IK must never see such a number). A value without a constant
// value is a finding of `check` and 0 here, as before.
struct Numbers {
  DiagnosticSink& sink;
  bool ok = true;

  double Value(const ast::ExprPtr& expr, const std::string& what) {
    const double value = Evaluate(expr.get()).value_or(0);
    if (std::isfinite(value)) return value;
    sink.Report(Code::LR610, expr ? expr->span : Span{}, what + " is not a finite number");
    ok = false;
    return 0;
  }
  // Box sizes, radii, lengths (m) and mesh scales (no unit).
  double Size(const ast::ExprPtr& expr, const std::string& what, bool metres = true) {
    const double value = Value(expr, what);
    if (value > 0 || !ok) return value;
    char number[64];
    std::snprintf(number, sizeof number, "%g%s", value, metres ? " m" : "");
    sink.Report(Code::LR610, expr ? expr->span : Span{},
                what + " is " + number + "; it must be positive");
    ok = false;
    return value;
  }
  Eigen::Vector3d Vec(const ast::Vec3& v, const std::string& what,
                      const std::array<const char*, 3>& axes = {"x", "y", "z"}) {
    const double x = Value(v.x, std::string(axes[0]) + " of " + what);
    const double y = Value(v.y, std::string(axes[1]) + " of " + what);
    const double z = Value(v.z, std::string(axes[2]) + " of " + what);
    return Eigen::Vector3d(x, y, z);
  }
  // `at (…) rpy (…)`; no `at`: a rotation only.
  Eigen::Isometry3d Place(const ast::Vec3* at, const std::optional<ast::Vec3>& rpy,
                          const std::string& what) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    if (at != nullptr) X.translation() = Vec(*at, "the position of " + what);
    if (rpy) {
      const Eigen::Vector3d angles =
          Vec(*rpy, "the orientation of " + what, {"the roll", "the pitch", "the yaw"});
      X.linear() = RotationFromRpy(angles.x(), angles.y(), angles.z());
    }
    return X;
  }
  // "joint value 2 of pose `p`"
  std::vector<double> Values(const std::vector<ast::ExprPtr>& exprs, const std::string& value,
                             const std::string& what) {
    std::vector<double> values;
    for (std::size_t i = 0; i < exprs.size(); ++i) {
      values.push_back(Value(exprs[i], value + " " + std::to_string(i + 1) + " of " + what));
    }
    return values;
  }
};

Eigen::VectorXd VectorOf(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

// `allow A with B;` as pairs of collision bodies: a robot or tool name stands for all its links.
std::set<std::pair<std::string, std::string>> AllowedPairs(const ast::Workcell& workcell,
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
  for (const ast::WorkcellItem& item : workcell.items) {
    const auto* allow = std::get_if<ast::AllowItem>(&item.item);
    if (allow == nullptr) continue;
    bool known = true;
    for (const ast::LinkName* name : {&allow->first, &allow->second}) {
      if (members.contains(name->name.name)) continue;
      known = false;
      Diagnostic& d = sink.Report(Code::LR105, name->name.span,
                                  "`" + name->name.name + "` is no link of the robot or the tool "
                                  "and no obstacle or object of workcell `" +
                                      workcell.name.name + "`");
      if (const std::string close = detail::ClosestName(name->name.name, names); !close.empty()) {
        d.help = "did you mean `" + close + "`?";
      }
    }
    if (!known) continue;
    for (const std::string& a : members[allow->first.name.name]) {
      for (const std::string& b : members[allow->second.name.name]) {
        if (a != b) pairs.insert({a, b});
      }
    }
  }
  return pairs;
}

// SRDF group states become taught joint poses (a workcell pose of the same name wins, also one
// left out with LR610); joints the state does not name keep the `home` values.
void AddNamedStates(Cell& cell, const std::set<std::string>& workcell_poses) {
  const RobotModel& robot = *cell.robot;
  for (const NamedState& state : robot.named_states) {
    if (workcell_poses.contains(state.name) || cell.poses.contains(state.name)) continue;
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
    cell.poses[taught.name] = std::move(taught);
  }
}

// A Cartesian `home` is solved once, as the pose table solves a Cartesian pose in a cell without
// a joint `home`: IK from zero joints (clamped into the limits), or from its `near`, preferring a
// collision-free solution in the cell as the workcell lays it out. Deterministic (the IK is).
// Without a solution it is LR601 at the pose, and runs start in no known configuration.
void SolveCartesianHome(Cell& cell, const TaughtPose& home, DiagnosticSink& sink) {
  const Eigen::VectorXd from =
      home.near ? *home.near : Eigen::VectorXd::Zero(static_cast<Eigen::Index>(cell.robot->dof()));
  bool accepted = false;
  const IkVerdict verdict = cell.kinematics->Solve(
      home.X_WT, from, [&](const Eigen::VectorXd& q) { return cell.world->Free(q); }, &accepted);
  if (const auto* unreachable = std::get_if<Unreachable>(&verdict)) {
    Diagnostic& d = sink.Report(Code::LR601, home.span,
                                "taught pose `home`, where every run starts, is unreachable: " +
                                    unreachable->detail);
    d.help = "teach `home` where the arm reaches it, or as joints: `pose home joints (…);`";
    cell.failed_poses.insert("home");
    return;
  }
  cell.home = std::get<Reachable>(verdict).q;
  cell.has_home = true;
  cell.home_solved = true;
}

}  // namespace

std::unique_ptr<Cell> BuildCell(const ast::Workcell& workcell, const std::string& workcell_path,
                                SourceManager& sources, DiagnosticSink& sink,
                                const VerifyOptions& options) {
  auto cell = std::make_unique<Cell>();
  cell->ast = &workcell;
  const fs::path folder = fs::path(workcell_path).parent_path();
  const ast::RobotItem* robot_item = nullptr;
  const ast::ToolItem* tool_item = nullptr;
  std::vector<WorldBody> bodies;
  std::set<std::pair<std::string, std::string>> contacts;
  for (const ast::WorkcellItem& item : workcell.items) {
    if (const auto* robot = std::get_if<ast::RobotItem>(&item.item)) robot_item = robot;
    if (const auto* tool = std::get_if<ast::ToolItem>(&item.item)) tool_item = tool;
    if (const auto* shape = std::get_if<ast::ShapeItem>(&item.item)) {
      WorldBody body;
      body.name = shape->name.name;
      body.movable = shape->movable;
      const std::string what = "`" + shape->name.name + "`";
      Numbers numbers{sink};
      body.shape.X_LG = numbers.Place(&shape->place.at, shape->place.rpy, what);
      switch (shape->kind) {
        case ast::ShapeKind::kBox:
          body.shape.kind = CollisionShape::Kind::kBox;
          body.shape.size = Eigen::Vector3d(numbers.Size(shape->size->x, "the size x of " + what),
                                            numbers.Size(shape->size->y, "the size y of " + what),
                                            numbers.Size(shape->size->z, "the size z of " + what));
          break;
        case ast::ShapeKind::kCylinder:
          body.shape.kind = CollisionShape::Kind::kCylinder;
          body.shape.radius = numbers.Size(shape->radius, "the radius of " + what);
          body.shape.length = numbers.Size(shape->length, "the length of " + what);
          break;
        case ast::ShapeKind::kSphere:
          body.shape.kind = CollisionShape::Kind::kSphere;
          body.shape.radius = numbers.Size(shape->radius, "the radius of " + what);
          break;
        case ast::ShapeKind::kMesh: {
          body.shape.kind = CollisionShape::Kind::kMesh;
          const fs::path mesh = folder / shape->file.value;
          const double scale =
              shape->scale ? numbers.Size(shape->scale, "the scale of " + what, false) : 1;
          if (!numbers.ok) break;
          body.shape.scale = Eigen::Vector3d::Constant(scale);
          const MeshLoad load = LoadMesh(mesh.string(), body.shape.scale);
          if (!load.mesh) {
            sink.Report(Code::LR610, shape->file_span,
                        "mesh `" + shape->file.value + "` of `" + shape->name.name + "` (relative to "
                        "the workcell): " + load.problem);
            cell->left_out.insert(body.name);
            continue;
          }
          body.shape.mesh_file = mesh.string();
          body.shape.mesh = load.mesh;
          break;
        }
      }
      if (!numbers.ok) {  // LR610 at the value
        cell->left_out.insert(body.name);
        continue;
      }
      if (body.movable) cell->objects.push_back({body.name, body.shape.X_LG});
      bodies.push_back(body);
    }
    if (const auto* contact = std::get_if<ast::ContactItem>(&item.item)) {
      contacts.insert({contact->first.name, contact->second.name});
    }
    if (const auto* bind = std::get_if<ast::BindItem>(&item.item)) {
      cell->binds[bind->interface_name.ToString()] = bind->device.name;
      cell->binds[bind->interface_name.parts.back().name] = bind->device.name;
      cell->bind_spans[bind->interface_name.parts.back().name] = item.span;
    }
  }
  if (robot_item == nullptr) {
    sink.Report(Code::LR610, workcell.name.span,
                "workcell `" + workcell.name.name + "` has no `robot`; nothing can be verified");
    return cell;
  }
  UrdfOptions robot_options;
  robot_options.packages = options.packages;
  robot_options.allowed_dirs = options.model_roots;
  if (robot_item->tip) {
    robot_options.tip_link = robot_item->tip->name.name;
    robot_options.tip_span = robot_item->tip->name.span;
  }
  if (tool_item != nullptr) {
    robot_options.mount_link = tool_item->mount.name;
    robot_options.mount_span = tool_item->mount.span;
  }
  if (robot_item->srdf) {
    robot_options.srdf_path = (folder / robot_item->srdf->value).string();
    robot_options.srdf_referenced_at = robot_item->srdf_span;
  }
  cell->robot_name = robot_item->name.name;
  cell->robot = LoadUrdf((folder / robot_item->urdf.value).string(), robot_options, sources, sink,
                         robot_item->urdf_span);
  if (!cell->robot) return cell;
  if (cell->robot->dof() == 0) {
    // Nothing moves: no pose can be reached and no motion made (and IK has nothing to vary).
    sink.Report(Code::LR610, robot_item->urdf_span,
                "robot `" + cell->robot->name + "` has no moving joints on its chain to `" +
                    cell->robot->links[cell->robot->tip_link].name +
                    "`; a robot that cannot move cannot be verified");
    return cell;
  }
  Numbers placement{sink};
  const Eigen::Isometry3d X_WB =
      placement.Place(&robot_item->base, robot_item->rpy, "robot `" + robot_item->name.name + "`");
  Eigen::Isometry3d X_ET = Eigen::Isometry3d::Identity();
  if (tool_item != nullptr) {
    const std::string tool = "tool `" + tool_item->name.name + "`";
    X_ET = placement.Place(&tool_item->tcp, tool_item->rpy, "the TCP of " + tool);
    cell->X_MTool = placement.Place(tool_item->mount_at ? &*tool_item->mount_at : nullptr,
                                    tool_item->mount_rpy, tool + " on its mount link");
  }
  if (!placement.ok) return cell;  // LR610 at the value: nothing can be placed
  cell->mount_link = cell->robot->tip_link;
  if (tool_item != nullptr) {
    cell->mount_link = cell->robot->FindLink(tool_item->mount.name);
    if (cell->mount_link < 0) return cell;  // LR610 from LoadUrdf, with the robot's links
    cell->tool_name = tool_item->name.name;
    UrdfOptions tool_options;
    tool_options.packages = options.packages;
    tool_options.allowed_dirs = options.model_roots;
    tool_options.chain = false;  // a tool is rigid during verification: fingers open
    Numbers open{sink};
    tool_options.open =
        open.Values(tool_item->open, "`open` value", "tool `" + tool_item->name.name + "`");
    if (!open.ok) return cell;  // LR610 at the value
    tool_options.open_span = tool_item->open_span;
    cell->tool = LoadUrdf((folder / tool_item->urdf.value).string(), tool_options, sources, sink,
                          tool_item->urdf_span);
    cell->suction = tool_item->suction;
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
  cell->world->SetAllowedContacts(contacts);
  const std::size_t dof = cell->robot->dof();
  auto joint_count_matches = [&](std::size_t count, Span span, const std::string& what) {
    if (count == dof) return true;
    sink.Report(Code::LR610, span,
                what + " has " + std::to_string(count) + " joint values; robot `" +
                    cell->robot->name + "` has " + std::to_string(dof) + " moving joints");
    return false;
  };
  std::set<std::string> workcell_poses;
  for (const ast::WorkcellItem& item : workcell.items) {
    const auto* pose = std::get_if<ast::PoseItem>(&item.item);
    if (pose == nullptr) continue;
    // A second pose of one name is LR102 (check); the first counts, as for LR109.
    if (!workcell_poses.insert(pose->name.name).second) continue;
    TaughtPose taught;
    taught.name = pose->name.name;
    taught.span = item.span;
    taught.joints = pose->is_joint_pose;
    const std::string what = "pose `" + pose->name.name + "`";
    Numbers numbers{sink};
    if (pose->is_joint_pose) {
      taught.q = VectorOf(numbers.Values(pose->joints, "joint value", what));
      const bool fits = joint_count_matches(pose->joints.size(), pose->joints_span, what);
      if (!numbers.ok || !fits) {
        cell->failed_poses.insert(taught.name);  // LR610 at the pose
        continue;
      }
    } else {
      taught.X_WT = numbers.Place(&*pose->at, pose->rpy, what);
      if (!numbers.ok) {
        cell->failed_poses.insert(taught.name);
        continue;
      }
      // A `near` that does not fit is LR610 and left out: IK starts where the robot comes from.
      Numbers near{sink};
      const std::vector<double> values = near.Values(pose->near, "`near` value", what);
      if (!pose->near.empty() && near.ok &&
          joint_count_matches(pose->near.size(), pose->near_span, "`near` of " + what)) {
        taught.near = VectorOf(values);
      }
    }
    if (taught.name == "home" && taught.joints) {
      cell->home = taught.q;
      cell->has_home = true;
    }
    cell->poses[taught.name] = std::move(taught);
  }
  if (!cell->has_home) cell->home = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof));
  if (auto home = cell->poses.find("home"); home != cell->poses.end() && !home->second.joints) {
    SolveCartesianHome(*cell, home->second, sink);
  }
  AddNamedStates(*cell, workcell_poses);
  if (!cell->has_home && !cell->failed_poses.contains("home") && cell->poses.contains("home")) {
    cell->home = cell->poses.at("home").q;  // an SRDF group state
    cell->has_home = true;
  }
  return cell;
}

}  // namespace lr::verification
