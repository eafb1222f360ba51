#include "verification/internal/collision_world.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcl/fcl.h>

namespace lr::verification {
namespace {

using CollisionObjectPtr = std::shared_ptr<fcl::CollisionObjectd>;

fcl::Transform3d ToFcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

std::shared_ptr<fcl::CollisionGeometryd> MakeGeometry(const CollisionShape& shape) {
  switch (shape.kind) {
    case CollisionShape::Kind::kBox:
      return std::make_shared<fcl::Boxd>(shape.size.x(), shape.size.y(), shape.size.z());
    case CollisionShape::Kind::kCylinder:
      return std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
    case CollisionShape::Kind::kSphere: return std::make_shared<fcl::Sphered>(shape.radius);
    case CollisionShape::Kind::kMesh: {
      Assimp::Importer importer;
      const aiScene* scene = importer.ReadFile(
          shape.mesh_file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
      if (scene == nullptr) return nullptr;
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      model->beginModel();
      for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* mesh = scene->mMeshes[m];
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
          const aiFace& face = mesh->mFaces[f];
          if (face.mNumIndices != 3) continue;
          fcl::Vector3d v[3];
          for (int k = 0; k < 3; ++k) {
            const aiVector3D& p = mesh->mVertices[face.mIndices[k]];
            v[k] = fcl::Vector3d(p.x * shape.scale.x(), p.y * shape.scale.y(), p.z * shape.scale.z());
          }
          model->addTriangle(v[0], v[1], v[2]);
        }
      }
      model->endModel();
      return model;
    }
  }
  return nullptr;
}

struct Part {
  std::string body;  // robot link, tool link or world body name
  bool movable = false;  // world bodies: an `object`
  CollisionObjectPtr object;
  Eigen::Isometry3d X_LG;
  int link = -1;       // robot link index, or -1
  bool tool = false;   // a tool link (rigid with the mount link)
};

}  // namespace

struct CollisionWorld::Impl {
  const RobotModel& robot;
  Eigen::Isometry3d X_WB;
  const RobotModel* tool = nullptr;
  int mount_link = -1;
  std::vector<Eigen::Isometry3d> X_MountTool;  // tool link poses in the mount link (rigid)
  std::vector<Part> moving;                    // robot and tool parts
  std::vector<Part> fixed;                     // world bodies
  std::vector<WorldBody> bodies;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> world;
  std::vector<std::pair<int, int>> self_pairs;  // indices into `moving`
  std::set<std::pair<std::string, std::string>> allowed;
  std::set<std::pair<std::string, std::string>> ignored;
  int attached = -1;  // index into `fixed`
  Eigen::Isometry3d X_MO = Eigen::Isometry3d::Identity();  // attached object in the mount link
  std::optional<Eigen::AlignedBox3d> grasp_zone;  // in the mount link frame

  explicit Impl(const RobotModel& r) : robot(r) {}

  bool Allowed(const std::string& a, const std::string& b) const {
    return allowed.contains({a, b}) || allowed.contains({b, a});
  }
  bool Ignored(const std::string& a, const std::string& b) const {
    return !ignored.empty() && (ignored.contains({a, b}) || ignored.contains({b, a}));
  }
  int FindBody(const std::string& name) const {
    for (std::size_t i = 0; i < fixed.size(); ++i) {
      if (fixed[i].body == name) return static_cast<int>(i);
    }
    return -1;
  }

  void Place(const Eigen::VectorXd& q) const {
    const std::vector<Eigen::Isometry3d> X_BL = robot.LinkPoses(q);
    for (const Part& part : moving) {
      const Eigen::Isometry3d X_WL = X_WB * X_BL[part.link];
      part.object->setTransform(ToFcl(X_WL * part.X_LG));
      part.object->computeAABB();
    }
    if (attached >= 0) {
      const Part& part = fixed[attached];
      part.object->setTransform(ToFcl(X_WB * X_BL[mount_link] * X_MO));
      part.object->computeAABB();
    }
  }
};

CollisionWorld::CollisionWorld(const RobotModel& robot, const Eigen::Isometry3d& X_WB,
                               const RobotModel* tool, int mount_link,
                               std::vector<WorldBody> bodies)
    : impl_(std::make_unique<Impl>(robot)) {
  Impl& w = *impl_;
  w.X_WB = X_WB;
  w.tool = tool;
  w.mount_link = mount_link;
  w.bodies = std::move(bodies);
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    for (const CollisionShape& shape : robot.links[l].shapes) {
      auto geometry = MakeGeometry(shape);
      if (!geometry) continue;
      w.moving.push_back({robot.links[l].name, false,
                          std::make_shared<fcl::CollisionObjectd>(geometry), shape.X_LG,
                          static_cast<int>(l), false});
    }
  }
  if (tool != nullptr && mount_link >= 0) {
    const Eigen::VectorXd none = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(tool->dof()));
    const std::vector<Eigen::Isometry3d> X_ToolL = tool->LinkPoses(none);
    for (std::size_t l = 0; l < tool->links.size(); ++l) {
      for (const CollisionShape& shape : tool->links[l].shapes) {
        auto geometry = MakeGeometry(shape);
        if (!geometry) continue;
        w.moving.push_back({tool->links[l].name, false,
                            std::make_shared<fcl::CollisionObjectd>(geometry),
                            X_ToolL[l] * shape.X_LG, mount_link, true});
      }
    }
    // The grasp zone: between the open fingers (links on prismatic joints) along the axis
    // that separates them, and within their common extent across it.
    // Fingers are the links on prismatic joints; a gripper drawn with fixed fingers has them as
    // its two leaf links with geometry.
    std::vector<std::size_t> finger_links;
    for (std::size_t l = 0; l < tool->links.size(); ++l) {
      const int joint = tool->links[l].parent_joint;
      if (joint >= 0 && tool->joints[joint].type == Joint::Type::kPrismatic) finger_links.push_back(l);
    }
    if (finger_links.size() != 2) {
      finger_links.clear();
      for (std::size_t l = 0; l < tool->links.size(); ++l) {
        const bool leaf = std::none_of(tool->joints.begin(), tool->joints.end(), [&](const Joint& j) {
          return j.parent_link == static_cast<int>(l);
        });
        if (leaf && tool->links[l].parent_joint >= 0 && !tool->links[l].shapes.empty()) {
          finger_links.push_back(l);
        }
      }
    }
    std::vector<Eigen::AlignedBox3d> fingers;
    for (std::size_t l : finger_links) {
      Eigen::AlignedBox3d box;
      for (const CollisionShape& shape : tool->links[l].shapes) {
        auto geometry = MakeGeometry(shape);
        if (!geometry) continue;
        geometry->computeLocalAABB();
        const Eigen::Isometry3d X = X_ToolL[l] * shape.X_LG;
        for (int corner = 0; corner < 8; ++corner) {
          const fcl::Vector3d& lo = geometry->aabb_local.min_;
          const fcl::Vector3d& hi = geometry->aabb_local.max_;
          box.extend(X * Eigen::Vector3d(corner & 1 ? hi.x() : lo.x(), corner & 2 ? hi.y() : lo.y(),
                                         corner & 4 ? hi.z() : lo.z()));
        }
      }
      if (!box.isEmpty()) fingers.push_back(box);
    }
    if (fingers.size() == 2) {
      const Eigen::Vector3d gap = fingers[1].center() - fingers[0].center();
      int axis = 0;
      gap.cwiseAbs().maxCoeff(&axis);
      const Eigen::AlignedBox3d& a = gap[axis] > 0 ? fingers[0] : fingers[1];
      const Eigen::AlignedBox3d& b = gap[axis] > 0 ? fingers[1] : fingers[0];
      Eigen::Vector3d lo = a.min().cwiseMax(b.min());
      Eigen::Vector3d hi = a.max().cwiseMin(b.max());
      lo[axis] = a.max()[axis];
      hi[axis] = b.min()[axis];
      const Eigen::AlignedBox3d zone(lo, hi);
      if (!zone.isEmpty()) w.grasp_zone = zone;
    }
  }
  // Self-collision pairs: robot links that are not adjacent; tool parts against robot links
  // other than the mount and its neighbour (the tool sits on the mount, and its parts are rigid
  // with each other).
  for (std::size_t a = 0; a < w.moving.size(); ++a) {
    for (std::size_t b = a + 1; b < w.moving.size(); ++b) {
      const Part& pa = w.moving[a];
      const Part& pb = w.moving[b];
      if (pa.tool && pb.tool) continue;
      if (pa.link == pb.link) continue;
      if (robot.Adjacent(pa.link, pb.link)) continue;
      // Links joined through fixed joints only are rigid with each other.
      w.self_pairs.push_back({static_cast<int>(a), static_cast<int>(b)});
    }
  }
  w.world = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
  for (const WorldBody& body : w.bodies) {
    auto geometry = MakeGeometry(body.shape);
    if (!geometry) continue;
    auto object = std::make_shared<fcl::CollisionObjectd>(geometry, ToFcl(body.shape.X_LG));
    object->computeAABB();
    w.fixed.push_back({body.name, body.movable, object, Eigen::Isometry3d::Identity(), -1, false});
  }
  for (const Part& part : w.fixed) w.world->registerObject(part.object.get());
  w.world->setup();
}

CollisionWorld::~CollisionWorld() = default;

void CollisionWorld::SetAllowedContacts(std::set<std::pair<std::string, std::string>> allowed) {
  impl_->allowed = std::move(allowed);
}

void CollisionWorld::Attach(const std::string& name, const Eigen::Isometry3d& X_MO) {
  Impl& w = *impl_;
  if (w.attached >= 0) {
    w.world->registerObject(w.fixed[w.attached].object.get());
    w.attached = -1;
  }
  for (std::size_t i = 0; i < w.fixed.size(); ++i) {
    if (w.fixed[i].body == name) {
      w.world->unregisterObject(w.fixed[i].object.get());
      w.attached = static_cast<int>(i);
      w.X_MO = X_MO;
    }
  }
  w.world->update();
}

void CollisionWorld::SetObjectPose(const std::string& name, const Eigen::Isometry3d& X_WO) {
  Impl& w = *impl_;
  const int index = w.FindBody(name);
  if (index < 0 || !w.fixed[index].movable) return;
  Part& part = w.fixed[index];
  part.object->setTransform(ToFcl(X_WO));
  part.object->computeAABB();
  if (index != w.attached) w.world->update(part.object.get());
}

Eigen::Isometry3d CollisionWorld::BodyPose(const std::string& name) const {
  const Impl& w = *impl_;
  const int index = w.FindBody(name);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (index < 0) return X;
  const fcl::Transform3d& T = w.fixed[index].object->getTransform();
  X.linear() = T.linear();
  X.translation() = T.translation();
  return X;
}

Eigen::Isometry3d CollisionWorld::MountPose(const Eigen::VectorXd& q) const {
  const Impl& w = *impl_;
  return w.X_WB * w.robot.LinkPoses(q)[w.mount_link];
}

void CollisionWorld::SetIgnoredContacts(std::set<std::pair<std::string, std::string>> ignored) {
  impl_->ignored = std::move(ignored);
}

std::vector<std::string> CollisionWorld::BodiesNear(const std::string& name,
                                                    double tolerance) const {
  const Impl& w = *impl_;
  std::vector<std::string> near;
  const int index = w.FindBody(name);
  if (index < 0) return near;
  for (std::size_t i = 0; i < w.fixed.size(); ++i) {
    if (static_cast<int>(i) == index) continue;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(w.fixed[index].object.get(), w.fixed[i].object.get(), request, result);
    if (result.min_distance <= tolerance) near.push_back(w.fixed[i].body);
  }
  return near;
}

std::size_t CollisionWorld::obstacle_count() const { return impl_->fixed.size(); }

StateCheck CollisionWorld::Check(const Eigen::VectorXd& q, bool with_clearance,
                                 bool allow_contacts) const {
  const Impl& w = *impl_;
  w.Place(q);
  StateCheck result;
  result.clearance = std::numeric_limits<double>::infinity();
  auto pair_check = [&](const fcl::CollisionObjectd* a, const fcl::CollisionObjectd* b,
                        const std::string& name_a, const std::string& name_b) {
    if (allow_contacts && w.Allowed(name_a, name_b)) return false;
    if (w.Ignored(name_a, name_b)) return false;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd collision;
    if (fcl::collide(a, b, request, collision) > 0) {
      if (!result.in_collision) {
        result.in_collision = true;
        result.body_a = name_a;
        result.body_b = name_b;
      }
      return true;
    }
    if (with_clearance) {
      fcl::DistanceRequestd distance_request;
      fcl::DistanceResultd distance;
      fcl::distance(a, b, distance_request, distance);
      if (distance.min_distance < result.clearance) {
        result.clearance = distance.min_distance;
        result.closest_a = name_a;
        result.closest_b = name_b;
      }
    }
    return false;
  };
  // Robot and tool against the world: the broad phase picks candidates.
  std::vector<const Part*> movers;
  for (const Part& part : w.moving) movers.push_back(&part);
  const Part* attached = w.attached >= 0 ? &w.fixed[w.attached] : nullptr;
  for (const Part* part : movers) {
    struct Candidates {
      std::vector<fcl::CollisionObjectd*> objects;
    } candidates;
    if (with_clearance) {
      for (const Part& f : w.fixed) {
        if (attached != &f) candidates.objects.push_back(f.object.get());
      }
    } else {
      struct Query {
        const fcl::CollisionObjectd* self;
        Candidates* out;
      } query{part->object.get(), &candidates};
      // The broad phase hands over both objects of a candidate pair, in either order.
      w.world->collide(part->object.get(), &query,
                       [](fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
                         auto* q = static_cast<Query*>(data);
                         q->out->objects.push_back(a == q->self ? b : a);
                         return false;
                       });
    }
    for (fcl::CollisionObjectd* object : candidates.objects) {
      std::string name;
      for (const Part& f : w.fixed) {
        if (f.object.get() == object) name = f.body;
      }
      pair_check(part->object.get(), object, part->body, name);
      if (result.in_collision && !with_clearance) return result;
    }
  }
  for (const auto& [a, b] : w.self_pairs) {
    // Bounding boxes first: most pairs are far apart, and the narrow phase is costly.
    if (!with_clearance && !w.moving[a].object->getAABB().overlap(w.moving[b].object->getAABB())) {
      continue;
    }
    pair_check(w.moving[a].object.get(), w.moving[b].object.get(), w.moving[a].body,
               w.moving[b].body);
    if (result.in_collision && !with_clearance) return result;
  }
  if (attached != nullptr) {
    for (const Part& f : w.fixed) {
      if (&f == attached) continue;
      pair_check(attached->object.get(), f.object.get(), attached->body, f.body);
    }
    for (const Part& part : w.moving) {
      if (part.tool) continue;  // held between the fingers
      if (part.link == w.mount_link) continue;
      pair_check(attached->object.get(), part.object.get(), attached->body, part.body);
    }
  }
  return result;
}

bool CollisionWorld::has_grasp_zone() const { return impl_->grasp_zone.has_value(); }

std::vector<std::string> CollisionWorld::ObjectsInGraspZone(const Eigen::VectorXd& q) const {
  const Impl& w = *impl_;
  std::vector<std::string> found;
  if (!w.grasp_zone) return found;
  const Eigen::Isometry3d X_WM = w.X_WB * w.robot.LinkPoses(q)[w.mount_link];
  Eigen::Isometry3d X_WZ = X_WM;
  X_WZ.translate(w.grasp_zone->center());
  const Eigen::Vector3d size = w.grasp_zone->sizes();
  fcl::CollisionObjectd zone(std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()),
                             ToFcl(X_WZ));
  for (const Part& part : w.fixed) {
    if (!part.movable) continue;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (fcl::collide(&zone, part.object.get(), request, result) > 0) found.push_back(part.body);
  }
  return found;
}

bool CollisionWorld::Free(const Eigen::VectorXd& q) const { return !Check(q, false).in_collision; }

std::vector<double> CollisionWorld::SweepRadii() const {
  const Impl& w = *impl_;
  const RobotModel& robot = w.robot;
  std::vector<double> radii(robot.dof(), 0.0);
  // For joint k: the farthest any part beyond it can be from its axis, bounded by the chain
  // lengths from the joint plus each part's bounding radius.
  for (std::size_t k = 0; k < robot.dof(); ++k) {
    const int joint_index = robot.dof_joints[k];
    double farthest = 0;
    for (const Part& part : w.moving) {
      // Is the part's link at or beyond this joint on the chain?
      double length = 0;
      bool beyond = false;
      for (int j = robot.links[part.link].parent_joint; j >= 0;
           j = robot.links[robot.joints[j].parent_link].parent_joint) {
        if (j == joint_index) {
          beyond = true;
          break;
        }
        length += robot.joints[j].X_PJ.translation().norm();
      }
      if (!beyond) continue;
      const auto& aabb = part.object->collisionGeometry()->aabb_local;
      const double part_radius = part.X_LG.translation().norm() + 0.5 * (aabb.max_ - aabb.min_).norm();
      farthest = std::max(farthest, length + part_radius);
    }
    if (w.attached >= 0) farthest += 0.3;  // a held object: bounded by the grasp zone reach
    const bool prismatic = robot.joints[joint_index].type == Joint::Type::kPrismatic;
    radii[k] = prismatic ? 1.0 : farthest;
  }
  return radii;
}

}  // namespace lr::verification
