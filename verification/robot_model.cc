// URDF loading: a pugixml pass finds what urdfdom would drop or reject silently (with lines for
// the findings), then urdfdom builds the model.
#include "verification/internal/robot_model.h"

#include <console_bridge/console.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <pugixml.hpp>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

namespace lr::verification {
namespace {

namespace fs = std::filesystem;

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                  pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

// Byte offset of a pugixml node in the text (pugixml keeps offsets when parsed in place).
std::uint32_t OffsetOf(const pugi::xml_node& node) {
  return static_cast<std::uint32_t>(node.offset_debug() < 0 ? 0 : node.offset_debug());
}

}  // namespace

double CollisionShape::BoundingRadius() const {
  double extent = 0;
  switch (kind) {
    case Kind::kBox: extent = 0.5 * size.norm(); break;
    case Kind::kCylinder: extent = std::hypot(radius, 0.5 * length); break;
    case Kind::kSphere: extent = radius; break;
    case Kind::kMesh: extent = 0.5 * scale.norm(); break;  // refined when the mesh is loaded
  }
  return X_LG.translation().norm() + extent;
}

int RobotModel::FindLink(std::string_view name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<Eigen::Isometry3d> RobotModel::LinkPoses(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Isometry3d> X(links.size(), Eigen::Isometry3d::Identity());
  for (const Joint& joint : joints) {
    Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();
    const double value = joint.dof >= 0 ? q[joint.dof] : joint.fixed_value;
    switch (joint.type) {
      case Joint::Type::kRevolute:
      case Joint::Type::kContinuous:
        X_JC.linear() = Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
        break;
      case Joint::Type::kPrismatic: X_JC.translation() = value * joint.axis; break;
      case Joint::Type::kFixed: break;
    }
    X[joint.child_link] = X[joint.parent_link] * joint.X_PJ * X_JC;
  }
  return X;
}

bool RobotModel::Adjacent(int a, int b) const {
  for (const Joint& joint : joints) {
    if ((joint.parent_link == a && joint.child_link == b) ||
        (joint.parent_link == b && joint.child_link == a)) {
      return true;
    }
  }
  return false;
}

std::optional<RobotModel> LoadUrdf(const std::string& path, const UrdfOptions& options,
                                   SourceManager& sources, DiagnosticSink& sink,
                                   Span referenced_at) {
  auto unreadable = [&](const std::string& message) {
    Diagnostic& d = sink.Report(Code::LR610, referenced_at, message);
    d.help = "give the path of a URDF file, relative to the workcell";
    return std::nullopt;
  };
  const std::string normal = fs::path(path).lexically_normal().generic_string();
  std::ifstream in(normal, std::ios::binary);
  if (!in) return unreadable("cannot read robot description `" + normal + "`");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const FileId file = sources.Add(normal, text);
  auto report = [&](std::uint32_t offset, std::string message) -> Diagnostic& {
    // pugixml gives the offset of an element's name; the span starts at its `<`.
    if (offset > 0 && offset <= text.size() && text[offset - 1] == '<') --offset;
    std::uint32_t end = offset;
    while (end < text.size() && text[end] != '>' && text[end] != '\n') ++end;
    if (end < text.size() && text[end] == '>') ++end;
    Diagnostic& d = sink.Report(Code::LR610, Span{file, offset, std::max(end, offset + 1)},
                                std::move(message));
    if (referenced_at.valid()) d.notes.push_back({"the workcell uses this file here", referenced_at});
    return d;
  };

  // Pass 1: what urdfdom drops or rejects without a line number.
  pugi::xml_document xml;
  const pugi::xml_parse_result parsed = xml.load_buffer(text.data(), text.size());
  if (!parsed) {
    report(static_cast<std::uint32_t>(parsed.offset),
           std::string("the URDF is not well-formed XML: ") + parsed.description());
    return std::nullopt;
  }
  const pugi::xml_node robot = xml.child("robot");
  if (!robot) {
    report(0, "the file has no `<robot>` element");
    return std::nullopt;
  }
  bool valid = true;
  const fs::path folder = fs::path(path).parent_path();
  std::map<std::string, std::string> mesh_files;  // URI -> resolved path
  for (pugi::xml_node joint : robot.children("joint")) {
    const std::string type = joint.attribute("type").as_string();
    if ((type == "revolute" || type == "prismatic") && !joint.child("limit")) {
      Diagnostic& d = report(OffsetOf(joint), "moving joint `" +
                                                  std::string(joint.attribute("name").as_string()) +
                                                  "` (" + type + ") has no `<limit>`");
      d.help = "add `<limit lower=\"…\" upper=\"…\" velocity=\"…\" effort=\"…\"/>`; "
               "verification needs position and velocity limits";
      valid = false;
    } else if ((type == "revolute" || type == "prismatic") &&
               !joint.child("limit").attribute("velocity")) {
      report(OffsetOf(joint.child("limit")),
             "joint `" + std::string(joint.attribute("name").as_string()) +
                 "` has no velocity limit; motion times need it");
      valid = false;
    }
  }
  for (pugi::xml_node link : robot.children("link")) {
    for (pugi::xml_node collision : link.children("collision")) {
      const pugi::xml_node geometry = collision.child("geometry");
      for (pugi::xml_node shape : geometry.children()) {
        const std::string kind = shape.name();
        if (kind == "box" || kind == "cylinder" || kind == "sphere") continue;
        if (kind == "mesh") {
          const std::string uri = shape.attribute("filename").as_string();
          fs::path resolved;
          if (uri.rfind("package://", 0) == 0) {
            const std::string rest = uri.substr(10);
            const std::string package = rest.substr(0, rest.find('/'));
            for (const auto& [name, dir] : options.packages) {
              if (name == package) resolved = fs::path(dir) / rest.substr(package.size() + 1);
            }
          } else if (uri.rfind("file://", 0) == 0) {
            resolved = uri.substr(7);
          } else {
            resolved = folder / uri;
          }
          std::error_code ec;
          const fs::path canonical = fs::weakly_canonical(resolved, ec);
          bool allowed = false;
          std::vector<std::string> dirs = options.allowed_dirs;
          dirs.push_back(folder.empty() ? "." : folder.string());
          for (const auto& [name, dir] : options.packages) dirs.push_back(dir);
          for (const std::string& dir : dirs) {
            const fs::path base = fs::weakly_canonical(dir, ec);
            const auto rel = canonical.lexically_relative(base);
            if (!rel.empty() && rel.begin()->string() != "..") allowed = true;
          }
          if (resolved.empty() || !fs::is_regular_file(resolved)) {
            report(OffsetOf(shape), "mesh `" + uri + "` of link `" +
                                        std::string(link.attribute("name").as_string()) +
                                        "` cannot be found");
            valid = false;
          } else if (!allowed) {
            report(OffsetOf(shape), "mesh `" + uri + "` lies outside the folders meshes may come "
                                    "from (the URDF's folder and the `--package` folders)");
            valid = false;
          } else {
            mesh_files[uri] = canonical.string();
          }
          continue;
        }
        Diagnostic& d = report(OffsetOf(shape),
                               "collision geometry `<" + kind + ">` of link `" +
                                   std::string(link.attribute("name").as_string()) +
                                   "` is not URDF; urdfdom would drop it without a word, leaving "
                                   "the link without collision geometry");
        d.help = "use `<box>`, `<cylinder>`, `<sphere>` or `<mesh>`";
        valid = false;
      }
    }
  }
  if (!valid) return std::nullopt;

  // Pass 2: urdfdom builds the model. Its console output is silenced; its verdict is reported.
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model) {
    report(OffsetOf(robot), "urdfdom cannot build a robot from this description (check link and "
                            "joint names, a single root link, and the numbers in attributes)");
    return std::nullopt;
  }
  RobotModel result;
  result.name = model->getName();
  result.file = path;
  std::map<std::string, int> link_index;
  // Links in a parent-before-child order, from the root.
  std::vector<urdf::LinkConstSharedPtr> order{model->getRoot()};
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (const auto& child : order[i]->child_links) order.push_back(child);
  }
  for (const auto& link : order) {
    Link out;
    out.name = link->name;
    for (const auto& collision : link->collision_array) {
      if (!collision || !collision->geometry) continue;
      CollisionShape shape;
      shape.X_LG = ToIsometry(collision->origin);
      switch (collision->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(*collision->geometry);
          shape.kind = CollisionShape::Kind::kBox;
          shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cylinder = static_cast<const urdf::Cylinder&>(*collision->geometry);
          shape.kind = CollisionShape::Kind::kCylinder;
          shape.radius = cylinder.radius;
          shape.length = cylinder.length;
          break;
        }
        case urdf::Geometry::SPHERE:
          shape.kind = CollisionShape::Kind::kSphere;
          shape.radius = static_cast<const urdf::Sphere&>(*collision->geometry).radius;
          break;
        case urdf::Geometry::MESH: {
          const auto& mesh = static_cast<const urdf::Mesh&>(*collision->geometry);
          shape.kind = CollisionShape::Kind::kMesh;
          shape.mesh_file = mesh_files[mesh.filename];
          shape.scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
          break;
        }
      }
      out.shapes.push_back(shape);
    }
    link_index[link->name] = static_cast<int>(result.links.size());
    result.links.push_back(std::move(out));
  }
  for (const auto& link : order) {
    const auto& joint = link->parent_joint;
    if (!joint) continue;
    Joint out;
    out.name = joint->name;
    out.parent_link = link_index[joint->parent_link_name];
    out.child_link = link_index[joint->child_link_name];
    out.X_PJ = ToIsometry(joint->parent_to_joint_origin_transform);
    out.axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
    if (out.axis.norm() > 0) out.axis.normalize();
    switch (joint->type) {
      case urdf::Joint::REVOLUTE: out.type = Joint::Type::kRevolute; break;
      case urdf::Joint::CONTINUOUS: out.type = Joint::Type::kContinuous; break;
      case urdf::Joint::PRISMATIC: out.type = Joint::Type::kPrismatic; break;
      default: out.type = Joint::Type::kFixed; break;  // fixed; floating/planar are not moved
    }
    if (joint->limits) {
      out.lower = joint->limits->lower;
      out.upper = joint->limits->upper;
      out.velocity = joint->limits->velocity;
    }
    if (out.type == Joint::Type::kContinuous) {
      out.lower = -2 * M_PI;
      out.upper = 2 * M_PI;
      if (out.velocity <= 0) out.velocity = 1.0;
    }
    out.fixed_value = options.off_chain_at_upper ? out.upper : out.lower;
    result.links[out.child_link].parent_joint = static_cast<int>(result.joints.size());
    result.joints.push_back(out);
  }
  result.root_link = 0;
  // The chain: root to the tip link (given, or the deepest link).
  int tip = -1;
  if (!options.tip_link.empty()) {
    tip = result.FindLink(options.tip_link);
    if (tip < 0) {
      Diagnostic& d = sink.Report(Code::LR610, referenced_at,
                                  "robot `" + result.name + "` has no link `" + options.tip_link +
                                      "` to mount the tool on");
      d.notes.push_back({"the robot description is here", Span{file, 0, 0}});
      return std::nullopt;
    }
  } else {
    int best_depth = -1;
    for (std::size_t l = 0; l < result.links.size(); ++l) {
      int depth = 0;
      for (int j = result.links[l].parent_joint; j >= 0;
           j = result.links[result.joints[j].parent_link].parent_joint) {
        ++depth;
      }
      if (depth > best_depth) {
        best_depth = depth;
        tip = static_cast<int>(l);
      }
    }
  }
  result.tip_link = tip;
  std::vector<int> chain;
  for (int j = options.chain ? result.links[tip].parent_joint : -1; j >= 0;
       j = result.links[result.joints[j].parent_link].parent_joint) {
    if (result.joints[j].type != Joint::Type::kFixed) chain.push_back(j);
  }
  std::reverse(chain.begin(), chain.end());
  for (std::size_t k = 0; k < chain.size(); ++k) {
    result.joints[chain[k]].dof = static_cast<int>(k);
    result.dof_joints.push_back(chain[k]);
  }
  return result;
}

}  // namespace lr::verification
