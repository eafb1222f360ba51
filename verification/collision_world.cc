#include "verification/internal/collision_world.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcl/fcl.h>

#include <map>
#include <mutex>

#include "verification/internal/link_graph.h"

namespace lr::verification {
namespace {

using CollisionObjectPtr = std::shared_ptr<fcl::CollisionObjectd>;

fcl::Transform3d ToFcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

// One BVH per mesh, shared by every part and world that uses it: building it is the costly part.
std::shared_ptr<fcl::CollisionGeometryd> MeshGeometry(const std::shared_ptr<const TriangleMesh>& mesh) {
  static std::mutex mutex;
  static std::map<const TriangleMesh*, std::pair<std::weak_ptr<const TriangleMesh>,
                                                 std::weak_ptr<fcl::BVHModel<fcl::OBBRSSd>>>>
      cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& [owner, weak] = cache[mesh.get()];
  if (auto cached = weak.lock(); cached && !owner.expired()) return cached;
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(mesh->triangles.size()), static_cast<int>(mesh->vertices.size()));
  for (const auto& t : mesh->triangles) {
    model->addTriangle(mesh->vertices[t[0]], mesh->vertices[t[1]], mesh->vertices[t[2]]);
  }
  model->endModel();
  model->computeLocalAABB();
  owner = mesh;
  weak = model;
  return model;
}

std::shared_ptr<fcl::CollisionGeometryd> MakeGeometry(const CollisionShape& shape) {
  switch (shape.kind) {
    case CollisionShape::Kind::kBox:
      return std::make_shared<fcl::Boxd>(shape.size.x(), shape.size.y(), shape.size.z());
    case CollisionShape::Kind::kCylinder:
      return std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
    case CollisionShape::Kind::kSphere: return std::make_shared<fcl::Sphered>(shape.radius);
    case CollisionShape::Kind::kMesh: {
      std::shared_ptr<const TriangleMesh> mesh = shape.mesh;
      if (!mesh) mesh = LoadMesh(shape.mesh_file, shape.scale).mesh;
      if (!mesh || mesh->triangles.empty()) return nullptr;
      return MeshGeometry(mesh);
    }
  }
  return nullptr;
}

// How deep two colliding objects overlap: the deepest contact FCL reports.
double PenetrationDepth(const fcl::CollisionObjectd* a, const fcl::CollisionObjectd* b) {
  fcl::CollisionRequestd request(8, true);
  fcl::CollisionResultd result;
  fcl::collide(a, b, request, result);
  double depth = 0;
  for (std::size_t k = 0; k < result.numContacts(); ++k) {
    depth = std::max(depth, result.getContact(k).penetration_depth);
  }
  return depth;
}

struct Part {
  std::string body;  // robot link, tool link or world body name
  bool movable = false;  // world bodies: an `object`
  CollisionObjectPtr object;
  Eigen::Isometry3d X_LG;  // robot parts: in the robot link; tool parts: in the mount link
  int link = -1;       // robot link index that places the part (the mount link for the tool)
  bool tool = false;   // a tool link (rigid with the mount link)
  int graph_link = -1;  // index in the LinkGraph (robot and tool parts)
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
  std::set<std::pair<std::string, std::string>> allowed;  // contacts in compliant motions
  std::set<std::pair<std::string, std::string>> ignored;
  CollisionFilters filters;
  int attached = -1;  // index into `fixed`
  Eigen::Isometry3d X_MO = Eigen::Isometry3d::Identity();  // attached object in the mount link
  std::optional<Eigen::AlignedBox3d> grasp_zone;  // in the mount link frame

  explicit Impl(const RobotModel& r) : robot(r) {}

  bool Allowed(const std::string& a, const std::string& b) const {
    return allowed.contains({a, b}) || allowed.contains({b, a});
  }
  bool Ignored(const std::string& a, const std::string& b) const {
    return (!ignored.empty() && (ignored.contains({a, b}) || ignored.contains({b, a}))) ||
           (!filters.allowed.empty() &&
            (filters.allowed.contains({a, b}) || filters.allowed.contains({b, a})));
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
                               std::vector<WorldBody> bodies, const Eigen::Isometry3d& X_MTool,
                               CollisionFilters filters)
    : impl_(std::make_unique<Impl>(robot)) {
  Impl& w = *impl_;
  w.X_WB = X_WB;
  w.tool = tool;
  w.mount_link = mount_link;
  w.bodies = std::move(bodies);
  w.filters = std::move(filters);
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    for (const CollisionShape& shape : robot.links[l].shapes) {
      auto geometry = MakeGeometry(shape);
      if (!geometry) continue;
      w.moving.push_back({robot.links[l].name, false,
                          std::make_shared<fcl::CollisionObjectd>(geometry), shape.X_LG,
                          static_cast<int>(l), false, static_cast<int>(l)});
    }
  }
  if (tool != nullptr && mount_link >= 0) {
    const Eigen::VectorXd none = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(tool->dof()));
    // Tool links in the mount link's frame: the tool's root sits at X_MTool.
    std::vector<Eigen::Isometry3d> X_ToolL = tool->LinkPoses(none);
    for (Eigen::Isometry3d& X : X_ToolL) X = X_MTool * X;
    for (std::size_t l = 0; l < tool->links.size(); ++l) {
      for (const CollisionShape& shape : tool->links[l].shapes) {
        auto geometry = MakeGeometry(shape);
        if (!geometry) continue;
        w.moving.push_back({tool->links[l].name, false,
                            std::make_shared<fcl::CollisionObjectd>(geometry),
                            X_ToolL[l] * shape.X_LG, mount_link, true,
                            static_cast<int>(robot.links.size() + l)});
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
  // Self-collision pairs: parts that move relative to each other, on bodies that are not
  // adjacent, in no filter of the robot's package (SRDF, drake groups) and not allowed by the
  // workcell. The tool's root is fixed to the mount link, so it is one body with it.
  const LinkGraph graph(robot, tool, mount_link);
  std::set<std::pair<std::string, std::string>> filtered;
  for (const RobotModel* model : {&robot, tool}) {
    if (model == nullptr) continue;
    for (const FilteredPair& pair : model->filtered_pairs) {
      filtered.insert({pair.link_a, pair.link_b});
      filtered.insert({pair.link_b, pair.link_a});
    }
  }
  for (std::size_t a = 0; a < w.moving.size(); ++a) {
    for (std::size_t b = a + 1; b < w.moving.size(); ++b) {
      const Part& pa = w.moving[a];
      const Part& pb = w.moving[b];
      if (!graph.MoveRelative(pa.graph_link, pb.graph_link)) continue;
      if (graph.Adjacent(pa.graph_link, pb.graph_link)) continue;
      if (filtered.contains({pa.body, pb.body}) || w.Ignored(pa.body, pb.body)) continue;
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
  const Part* attached = w.attached >= 0 ? &w.fixed[w.attached] : nullptr;
  // Returns true when the pair collides (and records it); touching within the contact tolerance
  // is not a collision, and for a movable object it is a contact that has no clearance to keep.
  auto pair_check = [&](const Part& pa, const Part& pb) {
    if (allow_contacts && w.Allowed(pa.body, pb.body)) return false;
    if (w.Ignored(pa.body, pb.body)) return false;
    const bool object_pair = pa.movable || pb.movable;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd collision;
    if (fcl::collide(pa.object.get(), pb.object.get(), request, collision) > 0) {
      const double tolerance = w.filters.suction && object_pair && (pa.tool || pb.tool)
                                   ? w.filters.suction_tolerance
                                   : w.filters.contact_tolerance;
      const double depth = PenetrationDepth(pa.object.get(), pb.object.get());
      if (depth > tolerance) {
        if (!result.in_collision) {
          result.in_collision = true;
          result.body_a = pa.body;
          result.body_b = pb.body;
          result.self_collision = pa.link >= 0 && pb.link >= 0 && &pa != attached && &pb != attached;
          result.penetration = depth;
        }
        return true;
      }
      if (with_clearance && !object_pair && 0 < result.clearance) {
        result.clearance = 0;
        result.closest_a = pa.body;
        result.closest_b = pb.body;
      }
      return false;
    }
    if (with_clearance) {
      fcl::DistanceRequestd distance_request;
      fcl::DistanceResultd distance;
      fcl::distance(pa.object.get(), pb.object.get(), distance_request, distance);
      // A movable object touching within the contact tolerance (the suction tolerance for a
      // cup) is a contact, not a clearance to keep.
      const double touching = w.filters.suction && object_pair && (pa.tool || pb.tool)
                                  ? w.filters.suction_tolerance
                                  : w.filters.contact_tolerance;
      if (distance.min_distance < result.clearance &&
          !(object_pair && distance.min_distance <= touching)) {
        result.clearance = distance.min_distance;
        result.closest_a = pa.body;
        result.closest_b = pb.body;
      }
    }
    return false;
  };
  auto part_of = [&](const fcl::CollisionObjectd* object) -> const Part* {
    for (const Part& f : w.fixed) {
      if (f.object.get() == object) return &f;
    }
    return nullptr;
  };
  // Robot and tool against the world: the broad phase picks candidates.
  for (const Part& part : w.moving) {
    std::vector<const Part*> candidates;
    if (with_clearance) {
      for (const Part& f : w.fixed) {
        if (attached != &f) candidates.push_back(&f);
      }
    } else {
      struct Query {
        const fcl::CollisionObjectd* self;
        std::vector<fcl::CollisionObjectd*> found;
      } query{part.object.get(), {}};
      // The broad phase hands over both objects of a candidate pair, in either order.
      w.world->collide(part.object.get(), &query,
                       [](fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
                         auto* q = static_cast<Query*>(data);
                         q->found.push_back(a == q->self ? b : a);
                         return false;
                       });
      for (fcl::CollisionObjectd* object : query.found) {
        if (const Part* f = part_of(object)) candidates.push_back(f);
      }
    }
    for (const Part* f : candidates) {
      pair_check(part, *f);
      if (result.in_collision && !with_clearance) return result;
    }
  }
  for (const auto& [a, b] : w.self_pairs) {
    // Bounding boxes first: most pairs are far apart, and the narrow phase is costly.
    if (!with_clearance && !w.moving[a].object->getAABB().overlap(w.moving[b].object->getAABB())) {
      continue;
    }
    pair_check(w.moving[a], w.moving[b]);
    if (result.in_collision && !with_clearance) return result;
  }
  if (attached != nullptr) {
    for (const Part& f : w.fixed) {
      if (&f == attached) continue;
      pair_check(*attached, f);
      if (result.in_collision && !with_clearance) return result;
    }
    for (const Part& part : w.moving) {
      if (part.tool) continue;  // held between the fingers
      if (part.link == w.mount_link) continue;
      pair_check(*attached, part);
      if (result.in_collision && !with_clearance) return result;
    }
  }
  return result;
}

bool CollisionWorld::has_grasp_zone() const {
  return impl_->grasp_zone.has_value() || impl_->filters.suction;
}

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

std::vector<std::string> CollisionWorld::ObjectsAtPoint(const Eigen::Vector3d& p_W,
                                                        double tolerance) const {
  const Impl& w = *impl_;
  std::vector<std::pair<double, std::string>> found;
  fcl::CollisionObjectd point(std::make_shared<fcl::Sphered>(1e-6),
                              ToFcl(Eigen::Isometry3d(Eigen::Translation3d(p_W))));
  for (const Part& part : w.fixed) {
    if (!part.movable || (w.attached >= 0 && &part == &w.fixed[w.attached])) continue;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(&point, part.object.get(), request, result);
    // A point inside the object is at distance 0 (FCL reports -1 or 0 for overlap).
    const double distance = std::max(0.0, result.min_distance);
    if (distance <= tolerance) found.push_back({distance, part.body});
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> names;
  for (auto& [distance, name] : found) names.push_back(std::move(name));
  return names;
}

std::optional<Eigen::Vector3d> CollisionWorld::NearestPointOn(const std::string& name,
                                                              const Eigen::Vector3d& p_W) const {
  const Impl& w = *impl_;
  const int index = w.FindBody(name);
  if (index < 0) return std::nullopt;
  fcl::CollisionObjectd point(std::make_shared<fcl::Sphered>(1e-9),
                              ToFcl(Eigen::Isometry3d(Eigen::Translation3d(p_W))));
  fcl::DistanceRequestd request(true);
  fcl::DistanceResultd result;
  fcl::distance(&point, w.fixed[index].object.get(), request, result);
  if (result.min_distance <= 0) return p_W;
  // FCL gives the nearest points in the world frame for primitive pairs.
  return Eigen::Vector3d(result.nearest_points[1]);
}

std::vector<std::pair<std::string, std::string>> CollisionWorld::SelfCollisionPairs() const {
  const Impl& w = *impl_;
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& [a, b] : w.self_pairs) {
    const std::string& x = w.moving[a].body;
    const std::string& y = w.moving[b].body;
    pairs.insert(x < y ? std::make_pair(x, y) : std::make_pair(y, x));
  }
  return {pairs.begin(), pairs.end()};
}

const CollisionFilters& CollisionWorld::filters() const { return impl_->filters; }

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
