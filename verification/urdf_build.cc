// urdfdom builds the model from the checked document. It is given only what verification reads
// (links with their collisions, joints with origin, axis, limit and mimic), so that an
// irrelevant part it refuses (a visual capsule, an inertial without `<inertia>`, a malformed
// `<safety_controller>`) cannot make a robot unusable. Its console output is captured, and its
// last message explains a refusal the checks did not foresee.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <limits>
#include <mutex>
#include <sstream>

#include "verification/internal/urdf_loader.h"

namespace lr::verification::detail {
namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return X;
}

bool MovingType(std::string_view type) {
  return type == "revolute" || type == "continuous" || type == "prismatic";
}

// `element` with its attributes but none of its children (what urdfdom reads of an origin, a
// shape or a limit), so that nothing else inside it reaches urdfdom.
pugi::xml_node CopyElement(pugi::xml_node parent, const pugi::xml_node& element) {
  pugi::xml_node copy = parent.append_child(element.name());
  for (const pugi::xml_attribute attribute : element.attributes()) copy.append_copy(attribute);
  return copy;
}

// The part of the URDF that verification reads, as text for urdfdom.
std::string Essentials(const pugi::xml_node& robot) {
  pugi::xml_document out;
  pugi::xml_node out_robot = out.append_child("robot");
  out_robot.append_attribute("name") = robot.attribute("name").value();
  for (const pugi::xml_node link : robot.children("link")) {
    pugi::xml_node out_link = out_robot.append_child("link");
    out_link.append_attribute("name") = link.attribute("name").value();
    for (const pugi::xml_node collision : link.children("collision")) {
      pugi::xml_node out_collision = out_link.append_child("collision");
      if (const pugi::xml_node origin = collision.child("origin")) {
        CopyElement(out_collision, origin);
      }
      // The checks let through exactly one shape element per geometry.
      pugi::xml_node geometry = out_collision.append_child("geometry");
      for (const pugi::xml_node shape : collision.child("geometry").children()) {
        if (shape.type() == pugi::node_element) CopyElement(geometry, shape);
      }
    }
  }
  for (const pugi::xml_node joint : robot.children("joint")) {
    pugi::xml_node out_joint = out_robot.append_child("joint");
    out_joint.append_attribute("name") = joint.attribute("name").value();
    const std::string type = joint.attribute("type").value();
    out_joint.append_attribute("type") = type.c_str();
    for (const char* part : {"origin", "parent", "child"}) {
      if (const pugi::xml_node element = joint.child(part)) CopyElement(out_joint, element);
    }
    if (!MovingType(type)) continue;
    if (const pugi::xml_node axis = joint.child("axis")) CopyElement(out_joint, axis);
    if (const pugi::xml_node mimic = joint.child("mimic")) CopyElement(out_joint, mimic);
    if (const pugi::xml_node limit = joint.child("limit")) {
      // urdfdom insists on `effort` and `velocity`; verification needs neither for a continuous
      // joint (velocity 1.0 then) nor effort at all.
      pugi::xml_node out_limit = CopyElement(out_joint, limit);
      if (!out_limit.attribute("effort")) out_limit.append_attribute("effort") = "0";
      if (!out_limit.attribute("velocity")) out_limit.append_attribute("velocity") = "0";
    }
  }
  std::ostringstream text;
  out.save(text, "", pugi::format_raw);
  return text.str();
}

// Collects urdfdom's messages instead of printing them.
class CaptureOutput : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) last_error = text;
  }
  std::string last_error;
};

urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const std::string& text, std::string& error) {
  // console_bridge's handler is global: one parse at a time.
  static std::mutex mutex;
  const std::lock_guard lock(mutex);
  CaptureOutput capture;
  console_bridge::useOutputHandler(&capture);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  console_bridge::noOutputHandler();
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  error = capture.last_error;
  return model;
}

CollisionShape ShapeOf(const urdf::Collision& collision, const CollisionMesh& mesh) {
  CollisionShape shape;
  shape.X_LG = ToIsometry(collision.origin);
  switch (collision.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*collision.geometry);
      shape.kind = CollisionShape::Kind::kBox;
      shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*collision.geometry);
      shape.kind = CollisionShape::Kind::kCylinder;
      shape.radius = cylinder.radius;
      shape.length = cylinder.length;
      break;
    }
    case urdf::Geometry::SPHERE:
      shape.kind = CollisionShape::Kind::kSphere;
      shape.radius = static_cast<const urdf::Sphere&>(*collision.geometry).radius;
      break;
    case urdf::Geometry::MESH: {
      const auto& urdf_mesh = static_cast<const urdf::Mesh&>(*collision.geometry);
      shape.kind = CollisionShape::Kind::kMesh;
      shape.mesh_file = mesh.path;
      shape.mesh = mesh.mesh;
      shape.scale = Eigen::Vector3d(urdf_mesh.scale.x, urdf_mesh.scale.y, urdf_mesh.scale.z);
      break;
    }
  }
  return shape;
}

Joint::Type TypeOf(int urdf_type) {
  switch (urdf_type) {
    case urdf::Joint::REVOLUTE:
      return Joint::Type::kRevolute;
    case urdf::Joint::CONTINUOUS:
      return Joint::Type::kContinuous;
    case urdf::Joint::PRISMATIC:
      return Joint::Type::kPrismatic;
    default:
      return Joint::Type::kFixed;  // fixed; floating and planar joints are not moved
  }
}

}  // namespace

std::optional<RobotModel> BuildModel(XmlFile& file, const pugi::xml_node& robot,
                                     const LinkMeshes& meshes) {
  std::string error;
  const urdf::ModelInterfaceSharedPtr model = ParseWithUrdfdom(Essentials(robot), error);
  if (!model) {
    file.Report(robot, "urdfdom cannot build a robot from this description" +
                           (error.empty() ? std::string() : " (urdfdom: " + error + ")"));
    return std::nullopt;
  }
  std::map<std::string, std::uint32_t> offsets;  // `link:NAME` / `joint:NAME` -> XML offset
  for (const pugi::xml_node element : robot.children()) {
    const std::string kind = element.name();
    if (kind != "link" && kind != "joint") continue;
    offsets[kind + ":" + element.attribute("name").as_string()] = file.SpanOf(element).begin;
  }

  RobotModel result;
  result.name = model->getName();
  result.file = file.path();
  result.file_id = file.file();
  std::map<std::string, int> link_index;
  // Links in a parent-before-child order, from the root.
  std::vector<urdf::LinkConstSharedPtr> order{model->getRoot()};
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (const auto& child : order[i]->child_links) order.push_back(child);
  }
  for (const auto& link : order) {
    Link out;
    out.name = link->name;
    out.offset = offsets["link:" + link->name];
    const std::vector<CollisionMesh>& link_meshes = meshes.at(link->name);
    if (link->collision_array.size() != link_meshes.size()) {
      file.Report(file.SpanAt(out.offset),
                  "urdfdom read " + std::to_string(link->collision_array.size()) + " of the " +
                      std::to_string(link_meshes.size()) + " `<collision>` elements of link `" +
                      link->name + "`");
      return std::nullopt;
    }
    for (std::size_t c = 0; c < link_meshes.size(); ++c) {
      const urdf::CollisionSharedPtr& collision = link->collision_array[c];
      if (!collision || !collision->geometry) continue;
      out.shapes.push_back(ShapeOf(*collision, link_meshes[c]));
    }
    link_index[link->name] = static_cast<int>(result.links.size());
    result.links.push_back(std::move(out));
  }
  std::vector<std::pair<int, std::string>> mimics;  // joint index -> leader name
  for (const auto& link : order) {
    const auto& joint = link->parent_joint;
    if (!joint) continue;
    Joint out;
    out.name = joint->name;
    out.offset = offsets["joint:" + joint->name];
    out.parent_link = link_index.at(joint->parent_link_name);
    out.child_link = link_index.at(joint->child_link_name);
    out.X_PJ = ToIsometry(joint->parent_to_joint_origin_transform);
    out.axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
    if (out.axis.norm() > 0) out.axis.normalize();
    out.type = TypeOf(joint->type);
    if (joint->limits) {
      out.lower = joint->limits->lower;
      out.upper = joint->limits->upper;
      out.velocity = joint->limits->velocity;
    }
    if (out.type == Joint::Type::kContinuous) {
      out.lower = -std::numeric_limits<double>::infinity();
      out.upper = std::numeric_limits<double>::infinity();
      // Without a velocity limit a continuous joint (a wheel, a spindle) moves at 1 rad/s, so that
      // motion times stay finite.
      if (!(out.velocity > 0)) out.velocity = 1.0;
    }
    if (out.type != Joint::Type::kFixed && joint->mimic) {
      out.mimic_multiplier = joint->mimic->multiplier;
      out.mimic_offset = joint->mimic->offset;
      mimics.emplace_back(static_cast<int>(result.joints.size()), joint->mimic->joint_name);
    }
    result.links[out.child_link].parent_joint = static_cast<int>(result.joints.size());
    result.joints.push_back(out);
  }
  for (const auto& [j, leader] : mimics) result.joints[j].mimic = result.FindJoint(leader);
  result.root_link = 0;
  result.tip_link = 0;
  return result;
}

}  // namespace lr::verification::detail
