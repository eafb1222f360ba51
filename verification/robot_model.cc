// The robot model and the URDF loader's driver: read, check every construct (with lines for the
// findings), let urdfdom build the model, choose the chain, place the joints off it, read the
// collision filters. The steps live in the files internal/urdf_loader.h lists.
#include "verification/internal/robot_model.h"

#include "verification/internal/urdf_loader.h"

namespace lr::verification {

double CollisionShape::BoundingRadius() const {
  if (kind == Kind::kMesh && mesh != nullptr && !mesh->triangles.empty()) {
    // The farthest corner of the mesh's box from the link origin bounds every vertex.
    double radius = 0;
    for (int corner = 0; corner < 8; ++corner) {
      radius = std::max(
          radius, (X_LG * mesh->bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)))
                      .norm());
    }
    return radius;
  }
  double extent = 0;
  switch (kind) {
    case Kind::kBox:
      extent = 0.5 * size.norm();
      break;
    case Kind::kCylinder:
      extent = std::hypot(radius, 0.5 * length);
      break;
    case Kind::kSphere:
      extent = radius;
      break;
    case Kind::kMesh:
      extent = 0.5 * scale.norm();
      break;  // not loaded: a unit cube, scaled
  }
  return X_LG.translation().norm() + extent;
}

int RobotModel::FindLink(std::string_view name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::FindJoint(std::string_view name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

double RobotModel::JointValue(int j, const Eigen::VectorXd& q) const {
  const Joint& joint = joints[static_cast<std::size_t>(j)];
  if (joint.dof >= 0) return q[joint.dof];
  // The loader refuses mimic cycles, so this recursion ends.
  if (joint.mimic >= 0)
    return joint.mimic_multiplier * JointValue(joint.mimic, q) + joint.mimic_offset;
  return joint.fixed_value;
}

std::vector<Eigen::Isometry3d> RobotModel::LinkPoses(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Isometry3d> X(links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();
    switch (joint.type) {
      case Joint::Type::kRevolute:
      case Joint::Type::kContinuous:
        X_JC.linear() =
            Eigen::AngleAxisd(JointValue(static_cast<int>(j), q), joint.axis).toRotationMatrix();
        break;
      case Joint::Type::kPrismatic:
        X_JC.translation() = JointValue(static_cast<int>(j), q) * joint.axis;
        break;
      case Joint::Type::kFixed:
        break;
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
  const std::optional<FileId> id =
      detail::ReadDescription(path, options, sources, sink, referenced_at);
  if (!id) return std::nullopt;
  detail::XmlFile file(sources, *id, sink, referenced_at, "the workcell uses this file here");
  pugi::xml_document xml;
  const pugi::xml_parse_result parsed = xml.load_buffer(file.text().data(), file.text().size());
  if (!parsed) {
    file.Report(file.SpanAt(static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, parsed.offset))),
                std::string("the URDF is not well-formed XML: ") + parsed.description());
    return std::nullopt;
  }
  const pugi::xml_node robot = xml.child("robot");
  if (!robot) {
    file.Report(file.SpanAt(0), "the file has no `<robot>` element");
    return std::nullopt;
  }

  // Every construct is checked before urdfdom sees it, so that each problem has its line.
  if (!detail::CheckTree(file, robot)) return std::nullopt;
  detail::CheckJoints(file, robot);
  const detail::MeshPaths paths(file.path(), options);
  detail::LinkMeshes meshes;
  detail::CheckLinks(file, robot, paths, meshes);
  if (file.errors() > 0) return std::nullopt;

  std::optional<RobotModel> model = detail::BuildModel(file, robot, meshes);
  if (!model || !detail::SelectChain(file, robot, options, *model)) return std::nullopt;
  detail::PlaceOffChainJoints(file, robot, options, *model);
  // Collision filters are an addition: a bad entry is reported and the robot stays usable.
  detail::ReadDrakeFilterGroups(file, robot, *model);
  detail::ReadSrdf(options, sources, sink, *model);
  detail::NoteLinksWithoutCollision(file, robot);
  return model;
}

void LoadSrdf(const UrdfOptions& options, SourceManager& sources, DiagnosticSink& sink,
              RobotModel& model) {
  detail::ReadSrdf(options, sources, sink, model);
}

}  // namespace lr::verification
