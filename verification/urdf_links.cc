// Links before urdfdom sees them: every `<collision>` has one known shape with positive, finite
// dimensions and a finite origin, and every collision mesh resolves, is allowed and loads. Visual
// geometry is never read (the published descriptions often leave its meshes out).
#include <cmath>

#include "verification/internal/urdf_loader.h"

namespace lr::verification::detail {
namespace {

// Positive dimensions: a box with a zero side or a sphere of radius 0 has no inside, and FCL
// treats negative sizes as garbage.
bool Positive(XmlFile& file, const pugi::xml_node& shape, const char* attribute, std::size_t count,
              const std::string& owner) {
  double values[3] = {0, 0, 0};
  const Read read = ReadNumbers(file, shape, attribute, count, owner, values);
  if (read == Read::kAbsent) {
    file.Report(shape, owner + " has no `" + attribute + "`");
    return false;
  }
  if (read == Read::kBad) return false;
  for (std::size_t i = 0; i < count; ++i) {
    if (values[i] <= 0) {
      file.Report(shape, "`" + std::string(attribute) + "=\"" + shape.attribute(attribute).value() +
                             "\"` of " + owner +
                             " is not positive; collision geometry needs a "
                             "size above zero");
      return false;
    }
  }
  return true;
}

CollisionMesh CheckMesh(XmlFile& file, const pugi::xml_node& mesh, const std::string& link,
                        const MeshPaths& paths) {
  const std::string owner = "the `<mesh>` of link `" + link + "`";
  const std::string uri = mesh.attribute("filename").as_string();
  if (uri.empty()) {
    file.Report(mesh, owner + " has no `filename`");
    return {};
  }
  double scale[3] = {1, 1, 1};
  if (ReadNumbers(file, mesh, "scale", 3, owner, scale) == Read::kBad) return {};
  if (scale[0] == 0 || scale[1] == 0 || scale[2] == 0) {
    file.Report(mesh, "`scale=\"" + std::string(mesh.attribute("scale").value()) + "\"` of " +
                          owner + " has a zero factor, which flattens the mesh");
    return {};
  }
  const MeshPaths::Resolved resolved = paths.Resolve(uri);
  if (!resolved.problem.empty()) {
    Diagnostic& d =
        file.Report(mesh, "mesh `" + uri + "` of link `" + link + "` " + resolved.problem);
    if (uri.starts_with("package://")) {
      d.help = "name the package's folder with `--package NAME=DIR`";
    }
    return {};
  }
  const MeshLoad load = LoadMesh(resolved.path, Eigen::Vector3d(scale[0], scale[1], scale[2]));
  if (!load.mesh) {
    file.Report(mesh, "mesh `" + uri + "` of link `" + link + "` cannot be used: " + load.problem);
    return {};
  }
  return {resolved.path, load.mesh};
}

CollisionMesh CheckCollision(XmlFile& file, const pugi::xml_node& collision,
                             const std::string& link, const MeshPaths& paths) {
  const std::string owner = "link `" + link + "`";
  if (const pugi::xml_node origin = collision.child("origin")) {
    double values[3];
    ReadNumbers(file, origin, "xyz", 3, "the collision `<origin>` of " + owner, values);
    ReadNumbers(file, origin, "rpy", 3, "the collision `<origin>` of " + owner, values);
  }
  const pugi::xml_node geometry = collision.child("geometry");
  if (!geometry) {
    file.Report(collision, "a `<collision>` of " + owner + " has no `<geometry>`");
    return {};
  }
  std::vector<pugi::xml_node> shapes;
  for (const pugi::xml_node shape : geometry.children()) {
    if (shape.type() == pugi::node_element) shapes.push_back(shape);
  }
  if (shapes.empty()) {
    file.Report(geometry, "the collision `<geometry>` of " + owner + " is empty");
    return {};
  }
  if (shapes.size() > 1) {
    // urdfdom takes the first shape and drops the others silently.
    file.Report(shapes[1], "the collision `<geometry>` of " + owner + " has " +
                               std::to_string(shapes.size()) +
                               " shapes; URDF takes one, give each its own `<collision>`");
    return {};
  }
  const pugi::xml_node shape = shapes[0];
  const std::string kind = shape.name();
  if (kind == "box") {
    Positive(file, shape, "size", 3, "the `<box>` of " + owner);
  } else if (kind == "cylinder") {
    Positive(file, shape, "radius", 1, "the `<cylinder>` of " + owner);
    Positive(file, shape, "length", 1, "the `<cylinder>` of " + owner);
  } else if (kind == "sphere") {
    Positive(file, shape, "radius", 1, "the `<sphere>` of " + owner);
  } else if (kind == "mesh") {
    return CheckMesh(file, shape, link, paths);
  } else {
    Diagnostic& d = file.Report(shape, "collision geometry `<" + kind + ">` of " + owner +
                                           " is not URDF; urdfdom would drop it without a word, "
                                           "leaving the link without collision geometry");
    d.help = "use `<box>`, `<cylinder>`, `<sphere>` or `<mesh>`";
  }
  return {};
}

}  // namespace

void CheckLinks(XmlFile& file, const pugi::xml_node& robot, const MeshPaths& paths,
                LinkMeshes& meshes) {
  for (const pugi::xml_node link : robot.children("link")) {
    const std::string name = link.attribute("name").as_string();
    std::vector<CollisionMesh>& out = meshes[name];
    // Only a link's own `<collision>` children: the same element inside a vendor block such as
    // drake's `<self_collision_checking>` is not collision geometry.
    for (const pugi::xml_node collision : link.children("collision")) {
      out.push_back(CheckCollision(file, collision, name, paths));
    }
  }
}

void NoteLinksWithoutCollision(XmlFile& file, const pugi::xml_node& robot) {
  std::vector<std::string> unseen;
  for (const pugi::xml_node link : robot.children("link")) {
    if (link.child("collision")) continue;
    const pugi::xml_node mass = link.child("inertial").child("mass");
    const double value = mass.attribute("value").as_double(0);
    // A pure frame (no visual, no mass) is meant to be bodiless; a link that is seen or weighs
    // something is a body the checks miss.
    if (link.child("visual") || (std::isfinite(value) && value > 0)) {
      unseen.push_back(link.attribute("name").as_string());
    }
  }
  if (unseen.empty()) return;
  const std::string robot_name = robot.attribute("name").as_string();
  const std::string message =
      unseen.size() == 1
          ? "link " + ListNames(unseen) + " of robot `" + robot_name +
                "` has a visual or a mass but no `<collision>`; collision and clearance checks "
                "cannot see it"
          : std::to_string(unseen.size()) + " links of robot `" + robot_name + "`, " +
                ListNames(unseen) +
                ", have a visual or a mass but no `<collision>`; collision and clearance checks "
                "cannot see them";
  Diagnostic& d = file.sink().Report(Code::LR617, file.SpanOf(robot), message);
  if (file.named_at().valid())
    d.notes.push_back({"the workcell uses this file here", file.named_at()});
  d.help =
      "give each link that is a body of the robot a `<collision>` (a box, a cylinder or a "
      "mesh around its visual)";
}

}  // namespace lr::verification::detail
