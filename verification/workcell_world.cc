#include "verification/internal/workcell_world.h"

#include <filesystem>

#include "analysis/constant.h"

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
          if (!fs::is_regular_file(mesh)) {
            sink.Report(Code::LR610, shape->file_span,
                        "mesh `" + shape->file.value + "` of `" + shape->name.name +
                            "` cannot be found (relative to the workcell)");
            continue;
          }
          body.shape.mesh_file = mesh.string();
          const double scale = shape->scale ? Evaluate(shape->scale.get()).value_or(1) : 1;
          body.shape.scale = Eigen::Vector3d::Constant(scale);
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
  if (tool_item != nullptr) robot_options.tip_link = tool_item->mount.name;
  cell->robot_name = robot_item->name.name;
  cell->robot = LoadUrdf((folder / robot_item->urdf.value).string(), robot_options, sources, sink,
                         robot_item->urdf_span);
  if (!cell->robot) return cell;
  Eigen::Isometry3d X_WB = Place(robot_item->base, robot_item->rpy);
  Eigen::Isometry3d X_ET = Eigen::Isometry3d::Identity();
  int mount = cell->robot->tip_link;
  if (tool_item != nullptr) {
    cell->tool_name = tool_item->name.name;
    UrdfOptions tool_options;
    tool_options.packages = options.packages;
    tool_options.chain = false;  // a tool is rigid during verification: fingers open
    cell->tool = LoadUrdf((folder / tool_item->urdf.value).string(), tool_options, sources, sink,
                          tool_item->urdf_span);
    X_ET = Place(tool_item->tcp, tool_item->rpy);
  }
  cell->kinematics = std::make_unique<Kinematics>(*cell->robot, X_WB, X_ET);
  cell->world = std::make_unique<CollisionWorld>(*cell->robot, X_WB,
                                                 cell->tool ? &*cell->tool : nullptr, mount,
                                                 std::move(bodies));
  cell->world->SetAllowedContacts(contacts);
  const std::size_t dof = cell->robot->dof();
  for (const ast::WorkcellItem& item : workcell.items) {
    const auto* pose = std::get_if<ast::PoseItem>(&item.item);
    if (pose == nullptr) continue;
    TaughtPose taught;
    taught.name = pose->name.name;
    taught.span = item.span;
    taught.joints = pose->is_joint_pose;
    if (pose->is_joint_pose) {
      taught.q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(pose->joints.size()));
      for (std::size_t j = 0; j < pose->joints.size(); ++j) {
        taught.q[static_cast<Eigen::Index>(j)] = Evaluate(pose->joints[j].get()).value_or(0);
      }
      if (pose->joints.size() != dof) {
        sink.Report(Code::LR610, pose->joints_span,
                    "pose `" + pose->name.name + "` has " + std::to_string(pose->joints.size()) +
                        " joint values; robot `" + cell->robot->name + "` has " +
                        std::to_string(dof) + " moving joints");
        continue;
      }
    } else {
      taught.X_WT = Place(*pose->at, pose->rpy);
    }
    if (taught.name == "home" && taught.joints) {
      cell->home = taught.q;
      cell->has_home = true;
    }
    cell->poses[taught.name] = std::move(taught);
  }
  if (!cell->has_home) cell->home = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof));
  return cell;
}

}  // namespace lr::verification
