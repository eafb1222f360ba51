#include "verification/internal/workcell_world.h"

#include <filesystem>

#include "analysis/constant.h"
#include "verification/internal/urdf_loader.h"

namespace lr::verification {
namespace {

namespace fs = std::filesystem;

Eigen::Vector3d Vec(const ast::Vec3& v) {
  return Eigen::Vector3d(Evaluate(v.x.get()).value_or(0), Evaluate(v.y.get()).value_or(0),
                         Evaluate(v.z.get()).value_or(0));
}

Eigen::Isometry3d Place(const ast::Vec3& at, const std::optional<ast::Vec3>& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vec(at);
  if (rpy) {
    const Eigen::Vector3d angles = Vec(*rpy);
    X.linear() = RotationFromRpy(angles.x(), angles.y(), angles.z());
  }
  return X;
}

}  // namespace

std::optional<double> Evaluate(const ast::Expr* expr) { return ConstantValue(expr); }

namespace {

std::vector<double> Values(const std::vector<ast::ExprPtr>& exprs) {
  std::vector<double> values;
  for (const ast::ExprPtr& expr : exprs) values.push_back(Evaluate(expr.get()).value_or(0));
  return values;
}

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

// SRDF group states become taught joint poses (a workcell pose of the same name wins); joints the
// state does not name keep the `home` values.
void AddNamedStates(Cell& cell) {
  const RobotModel& robot = *cell.robot;
  for (const NamedState& state : robot.named_states) {
    if (cell.poses.contains(state.name)) continue;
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
      body.shape.X_LG = Place(shape->place.at, shape->place.rpy);
      switch (shape->kind) {
        case ast::ShapeKind::kBox:
          body.shape.kind = CollisionShape::Kind::kBox;
          body.shape.size = Vec(*shape->size);
          break;
        case ast::ShapeKind::kCylinder:
          body.shape.kind = CollisionShape::Kind::kCylinder;
          body.shape.radius = Evaluate(shape->radius.get()).value_or(0);
          body.shape.length = Evaluate(shape->length.get()).value_or(0);
          break;
        case ast::ShapeKind::kSphere:
          body.shape.kind = CollisionShape::Kind::kSphere;
          body.shape.radius = Evaluate(shape->radius.get()).value_or(0);
          break;
        case ast::ShapeKind::kMesh: {
          body.shape.kind = CollisionShape::Kind::kMesh;
          const fs::path mesh = folder / shape->file.value;
          const double scale = shape->scale ? Evaluate(shape->scale.get()).value_or(1) : 1;
          body.shape.scale = Eigen::Vector3d::Constant(scale);
          const MeshLoad load = LoadMesh(mesh.string(), body.shape.scale);
          if (!load.mesh) {
            sink.Report(Code::LR610, shape->file_span,
                        "mesh `" + shape->file.value + "` of `" + shape->name.name + "` (relative to "
                        "the workcell): " + load.problem);
            continue;
          }
          body.shape.mesh_file = mesh.string();
          body.shape.mesh = load.mesh;
          break;
        }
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
  Eigen::Isometry3d X_WB = Place(robot_item->base, robot_item->rpy);
  Eigen::Isometry3d X_ET = Eigen::Isometry3d::Identity();
  cell->mount_link = cell->robot->tip_link;
  if (tool_item != nullptr) {
    cell->mount_link = cell->robot->FindLink(tool_item->mount.name);
    if (cell->mount_link < 0) return cell;  // LR610 from LoadUrdf, with the robot's links
    cell->tool_name = tool_item->name.name;
    UrdfOptions tool_options;
    tool_options.packages = options.packages;
    tool_options.allowed_dirs = options.model_roots;
    tool_options.chain = false;  // a tool is rigid during verification: fingers open
    tool_options.open = Values(tool_item->open);
    tool_options.open_span = tool_item->open_span;
    cell->tool = LoadUrdf((folder / tool_item->urdf.value).string(), tool_options, sources, sink,
                          tool_item->urdf_span);
    X_ET = Place(tool_item->tcp, tool_item->rpy);
    if (tool_item->mount_at) cell->X_MTool = Place(*tool_item->mount_at, tool_item->mount_rpy);
    if (!tool_item->mount_at && tool_item->mount_rpy) {
      const Eigen::Vector3d angles = Vec(*tool_item->mount_rpy);
      cell->X_MTool.linear() = RotationFromRpy(angles.x(), angles.y(), angles.z());
    }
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
  for (const ast::WorkcellItem& item : workcell.items) {
    const auto* pose = std::get_if<ast::PoseItem>(&item.item);
    if (pose == nullptr) continue;
    TaughtPose taught;
    taught.name = pose->name.name;
    taught.span = item.span;
    taught.joints = pose->is_joint_pose;
    if (pose->is_joint_pose) {
      taught.q = VectorOf(Values(pose->joints));
      if (!joint_count_matches(pose->joints.size(), pose->joints_span,
                               "pose `" + pose->name.name + "`")) {
        continue;
      }
    } else {
      taught.X_WT = Place(*pose->at, pose->rpy);
      if (!pose->near.empty() &&
          joint_count_matches(pose->near.size(), pose->near_span,
                              "`near` of pose `" + pose->name.name + "`")) {
        taught.near = VectorOf(Values(pose->near));
      }
    }
    if (taught.name == "home" && taught.joints) {
      cell->home = taught.q;
      cell->has_home = true;
    }
    cell->poses[taught.name] = std::move(taught);
  }
  if (!cell->has_home) cell->home = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof));
  AddNamedStates(*cell);
  if (!cell->has_home && cell->poses.contains("home")) {
    cell->home = cell->poses.at("home").q;
    cell->has_home = true;
  }
  return cell;
}

}  // namespace lr::verification
