// Workcells (docs/language.md, Workcells): names of bodies and poses (LR102), units of every
// value (LR301, LR302), contacts (LR105) and bindings (LR101, LR609).
#include <map>

#include "analysis/internal/closest_name.h"
#include "analysis/internal/fix_edits.h"
#include "analysis/internal/resolve_context.h"

namespace lr::internal {
namespace {

const Type kLength = Type::Quantity(Dimension::Of(1, 0, 0, 0));
const Type kAngle = Type::Quantity(Dimension::Of(0, 0, 0, 1));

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
}

}  // namespace lr::internal
