// Workcells (docs/language.md, Workcells): names of bodies and poses (LR102), units of every
// value (LR301, LR302), contacts (LR105) and bindings (LR101, LR609); then the workcell resolved
// once into its typed value (frontend/workcell_value.h), which every later phase reads.
#include <filesystem>
#include <map>

#include "analysis/constant.h"
#include "analysis/internal/closest_name.h"
#include "analysis/internal/fix_edits.h"
#include "analysis/internal/resolve_context.h"

namespace lr::internal {
namespace {

const Type kLength = Type::Quantity(Dimension::Of(1, 0, 0, 0));
const Type kAngle = Type::Quantity(Dimension::Of(0, 0, 0, 1));

// The value of one expression in SI units: 0 without a constant value (LR301/LR302 above say
// why); a number that is not finite stays so, for verification's LR610 where it is written.
WorkcellNumber NumberOf(const ast::ExprPtr& expr) {
  return {ConstantValue(expr.get()).value_or(0), expr ? expr->span : Span{}};
}

WorkcellVector VectorOf(const ast::Vec3& v) { return {NumberOf(v.x), NumberOf(v.y), NumberOf(v.z)}; }

std::optional<WorkcellVector> VectorOf(const std::optional<ast::Vec3>& v) {
  if (!v) return std::nullopt;
  return VectorOf(*v);
}

std::vector<WorkcellNumber> NumbersOf(const std::vector<ast::ExprPtr>& exprs) {
  std::vector<WorkcellNumber> numbers;
  for (const ast::ExprPtr& expr : exprs) numbers.push_back(NumberOf(expr));
  return numbers;
}

WorkcellName NameOf(const ast::Identifier& identifier) { return {identifier.name, identifier.span}; }

WorkcellFile FileOf(const std::filesystem::path& folder, const ast::StringLiteral& literal,
                    Span span) {
  return {literal.value, (folder / literal.value).string(), span};
}

WorkcellShape::Kind KindOf(ast::ShapeKind kind) {
  switch (kind) {
    case ast::ShapeKind::kBox: return WorkcellShape::Kind::kBox;
    case ast::ShapeKind::kCylinder: return WorkcellShape::Kind::kCylinder;
    case ast::ShapeKind::kSphere: return WorkcellShape::Kind::kSphere;
    case ast::ShapeKind::kMesh: return WorkcellShape::Kind::kMesh;
  }
  return WorkcellShape::Kind::kBox;
}

// The workcell as data: every value evaluated once, bodies and poses by handle, files relative
// to the workcell's folder. Findings stay with the checks above and with verification (LR610),
// which knows the robot; this only reads.
WorkcellValue ValueOf(const ast::Workcell& cell, const std::string& path) {
  WorkcellValue value;
  value.name = NameOf(cell.name);
  value.path = path;
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::map<std::string, PoseId> poses;
  for (const ast::WorkcellItem& item : cell.items) {
    if (const auto* robot = std::get_if<ast::RobotItem>(&item.item)) {
      WorkcellRobot& out = value.robot.emplace();
      out.name = NameOf(robot->name);
      out.urdf = FileOf(folder, robot->urdf, robot->urdf_span);
      if (robot->srdf) out.srdf = FileOf(folder, *robot->srdf, robot->srdf_span);
      if (robot->tip) out.tip = NameOf(robot->tip->name);
      out.base = {VectorOf(robot->base), VectorOf(robot->rpy)};
    } else if (const auto* tool = std::get_if<ast::ToolItem>(&item.item)) {
      WorkcellTool& out = value.tool.emplace();
      out.name = NameOf(tool->name);
      out.urdf = FileOf(folder, tool->urdf, tool->urdf_span);
      out.mount = NameOf(tool->mount);
      out.on_mount = {VectorOf(tool->mount_at), VectorOf(tool->mount_rpy)};
      out.tcp = {VectorOf(tool->tcp), VectorOf(tool->rpy)};
      out.open = NumbersOf(tool->open);
      out.open_span = tool->open_span;
      out.suction = tool->suction;
    } else if (const auto* shape = std::get_if<ast::ShapeItem>(&item.item)) {
      WorkcellBody body;
      body.name = NameOf(shape->name);
      body.movable = shape->movable;
      body.shape.kind = KindOf(shape->kind);
      body.shape.size = VectorOf(shape->size);
      body.shape.radius = NumberOf(shape->radius);
      body.shape.length = NumberOf(shape->length);
      if (shape->kind == ast::ShapeKind::kMesh) {
        body.shape.mesh = FileOf(folder, shape->file, shape->file_span);
      }
      if (shape->scale) body.shape.scale = NumberOf(shape->scale);
      body.place = {VectorOf(shape->place.at), VectorOf(shape->place.rpy)};
      value.bodies.push_back(std::move(body));
    } else if (const auto* pose = std::get_if<ast::PoseItem>(&item.item)) {
      // A second pose of one name is LR102 (above); the first counts, as for LR109.
      const PoseId id{static_cast<std::uint32_t>(value.poses.size())};
      if (!poses.try_emplace(pose->name.name, id).second) continue;
      WorkcellPose out;
      out.name = NameOf(pose->name);
      out.span = item.span;
      out.joints = pose->is_joint_pose;
      out.q = NumbersOf(pose->joints);
      out.joints_span = pose->joints_span;
      out.X_WT = {VectorOf(pose->at), VectorOf(pose->rpy)};
      out.near = NumbersOf(pose->near);
      out.near_span = pose->near_span;
      value.poses.push_back(std::move(out));
    } else if (const auto* allow = std::get_if<ast::AllowItem>(&item.item)) {
      value.allows.push_back({NameOf(allow->first.name), NameOf(allow->second.name)});
    }
  }
  // Contacts and bindings name bodies and devices declared anywhere in the workcell.
  auto body_named = [&](const std::string& name) -> std::optional<BodyId> {
    for (std::size_t b = 0; b < value.bodies.size(); ++b) {
      if (value.bodies[b].name.name == name) return BodyId{static_cast<std::uint32_t>(b)};
    }
    return std::nullopt;
  };
  for (const ast::WorkcellItem& item : cell.items) {
    if (const auto* contact = std::get_if<ast::ContactItem>(&item.item)) {
      value.contacts.push_back({NameOf(contact->first), NameOf(contact->second),
                                body_named(contact->first.name), body_named(contact->second.name)});
    } else if (const auto* bind = std::get_if<ast::BindItem>(&item.item)) {
      WorkcellBinding binding;
      binding.interface = bind->interface_name.ToString();
      binding.interface_simple = bind->interface_name.parts.back().name;
      binding.device_name = bind->device.name;
      if (value.robot && value.robot->name.name == bind->device.name) {
        binding.device = WorkcellDevice::kRobot;
      } else if (value.tool && value.tool->name.name == bind->device.name) {
        binding.device = WorkcellDevice::kTool;
      }
      binding.span = item.span;
      value.bindings.push_back(std::move(binding));
    }
  }
  return value;
}

}  // namespace

void CheckWorkcell(ResolveContext& context, const ModelSymbol& model) {
  FileScope& scope = *context.scopes[model.file_index];
  const ast::Workcell& cell = std::get<ast::Workcell>(model.file->model);
  ExprEnv env;
  env.where = "workcell `" + model.name + "`";
  env.names_allowed = false;
  env.names_forbidden_reason = "workcell values are constants (literals with units)";

  auto expect = [&](const ast::ExprPtr& expr, const Type& type, std::string_view what) {
    if (!expr) return;
    const Type value = context.checker.Check(*expr, env);
    context.checker.CheckAssignable(type, value, *expr, Code::LR301, what);
  };
  auto expect_vec = [&](const ast::Vec3& vec, const Type& type, std::string_view what) {
    expect(vec.x, type, std::string(what) + " x");
    expect(vec.y, type, std::string(what) + " y");
    expect(vec.z, type, std::string(what) + " z");
  };
  auto expect_rpy = [&](const std::optional<ast::Vec3>& rpy) {
    if (!rpy) return;
    expect(rpy->x, kAngle, "roll");
    expect(rpy->y, kAngle, "pitch");
    expect(rpy->z, kAngle, "yaw");
  };

  // Revolute joints take angles, prismatic ones lengths; which is which is known once the URDF
  // is read (verification), so either is accepted here.
  auto expect_joint_value = [&](const ast::Expr& joint, const std::string& what) {
    const Type value = context.checker.Check(joint, env);
    if (value.is_error() || value == kAngle || value == kLength || IsZeroLiteral(joint)) return;
    context.sink.Report(
        value.kind == Type::Kind::kQuantity || value.is_numeric() ? Code::LR302 : Code::LR301,
        joint.span,
        what + " is " + DescribeType(value) +
            "; joint values are angles (revolute) or lengths (prismatic)");
  };

  std::map<std::string, const ast::Identifier*> bodies;
  std::map<std::string, const ast::Identifier*> poses;
  std::map<std::string, const ast::Identifier*> devices;
  auto declare = [&](std::map<std::string, const ast::Identifier*>& names,
                     const ast::Identifier& name, std::string_view what) {
    if (auto [it, inserted] = names.try_emplace(name.name, &name); !inserted) {
      Diagnostic& d = context.sink.Report(Code::LR102, name.span,
                                          std::string(what) + " `" + name.name +
                                              "` is declared twice in workcell `" + model.name +
                                              "`");
      d.notes.push_back({"first declared here", it->second->span});
    }
  };

  for (const ast::WorkcellItem& item : cell.items) {
    if (const auto* robot = std::get_if<ast::RobotItem>(&item.item)) {
      declare(bodies, robot->name, "body");
      devices.try_emplace(robot->name.name, &robot->name);
      expect_vec(robot->base, kLength, "robot base");
      expect_rpy(robot->rpy);
    } else if (const auto* tool = std::get_if<ast::ToolItem>(&item.item)) {
      declare(bodies, tool->name, "body");
      devices.try_emplace(tool->name.name, &tool->name);
      if (tool->mount_at) expect_vec(*tool->mount_at, kLength, "tool mount position");
      expect_rpy(tool->mount_rpy);
      expect_vec(tool->tcp, kLength, "tool centre point");
      expect_rpy(tool->rpy);
      for (const ast::ExprPtr& value : tool->open) {
        expect_joint_value(*value, "`open` value of tool `" + tool->name.name + "`");
      }
    } else if (const auto* shape = std::get_if<ast::ShapeItem>(&item.item)) {
      declare(bodies, shape->name, shape->movable ? "object" : "obstacle");
      if (shape->size) expect_vec(*shape->size, kLength, "box size");
      expect(shape->radius, kLength, "radius");
      expect(shape->length, kLength, "length");
      if (shape->scale) {
        const Type value = context.checker.Check(*shape->scale, env);
        context.checker.CheckAssignable(Type::Of(Type::Kind::kDouble), value, *shape->scale,
                                        Code::LR301, "mesh scale");
      }
      expect_vec(shape->place.at, kLength, "position");
      expect_rpy(shape->place.rpy);
    } else if (const auto* pose = std::get_if<ast::PoseItem>(&item.item)) {
      declare(poses, pose->name, "pose");
      if (pose->is_joint_pose) {
        for (const ast::ExprPtr& joint : pose->joints) {
          expect_joint_value(*joint, "joint value of pose `" + pose->name.name + "`");
        }
      } else {
        expect_vec(*pose->at, kLength, "pose position");
        expect_rpy(pose->rpy);
        for (const ast::ExprPtr& joint : pose->near) {
          expect_joint_value(*joint, "`near` value of pose `" + pose->name.name + "`");
        }
      }
    }
  }
  for (const ast::WorkcellItem& item : cell.items) {
    if (const auto* contact = std::get_if<ast::ContactItem>(&item.item)) {
      for (const ast::Identifier* name : {&contact->first, &contact->second}) {
        if (!bodies.contains(name->name)) {
          Diagnostic& d = context.sink.Report(
              Code::LR105, name->span,
              "`" + name->name + "` is not a body of workcell `" + model.name +
                  "` (robot, tool, obstacle or object)");
          std::vector<std::string> names;
          for (const auto& [body, identifier] : bodies) names.push_back(body);
          if (std::string best = ClosestName(name->name, names); !best.empty()) {
            d.help = "did you mean `" + best + "`?";
            d.fix = RenameFix(name->span, name->name, best);
          }
        }
      }
    } else if (const auto* bind = std::get_if<ast::BindItem>(&item.item)) {
      const InterfaceSymbol* interface = scope.ResolveInterface(bind->interface_name);
      if (interface != nullptr && !interface->robot_api) {
        context.sink.Report(Code::LR301, bind->interface_name.span,
                            "`" + bind->interface_name.ToString() +
                                "` is a domain interface; only robot API interfaces are bound "
                                "to devices");
      }
      if (!devices.contains(bind->device.name)) {
        Diagnostic& d = context.sink.Report(
            Code::LR609, bind->device.span,
            "`" + bind->interface_name.ToString() + "` is bound to `" + bind->device.name +
                "`, which is neither the robot nor the tool of workcell `" + model.name + "`");
        std::vector<std::string> names, plain;
        for (const auto& [name, identifier] : devices) {
          names.push_back("`" + name + "`");
          plain.push_back(name);
        }
        if (std::string best = ClosestName(bind->device.name, plain); !best.empty()) {
          d.help = "did you mean `" + best + "`?";
          d.fix = RenameFix(bind->device.span, bind->device.name, best);
        }
        if (!names.empty()) {
          std::string list;
          for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
          d.notes.push_back({"the devices are " + list, Span{}});
        }
      }
    }
  }
  context.program.workcells.insert_or_assign(
      &model, ValueOf(cell, context.program.models().files[model.file_index].display_path));
}

}  // namespace lr::internal
