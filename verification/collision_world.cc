#include "verification/internal/collision_world.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcl/fcl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>

#include "verification/internal/collision_prefilter.h"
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

// The bounding volume of a geometry in its own frame: the box itself for a box, and a sphere
// that holds it (for a mesh around its box's centre, out to its farthest vertex).
LocalBound BoundOf(const fcl::CollisionGeometryd& geometry) {
  LocalBound bound;
  switch (geometry.getNodeType()) {
    case fcl::GEOM_BOX:
      bound.box = true;
      bound.half = 0.5 * static_cast<const fcl::Boxd&>(geometry).side;
      bound.radius = bound.half.norm();
      return bound;
    case fcl::GEOM_SPHERE: bound.radius = static_cast<const fcl::Sphered&>(geometry).radius; return bound;
    case fcl::GEOM_CYLINDER: {
      const auto& cylinder = static_cast<const fcl::Cylinderd&>(geometry);
      bound.radius = std::hypot(cylinder.radius, 0.5 * cylinder.lz);
      bound.box = true;
      bound.half = Eigen::Vector3d(cylinder.radius, cylinder.radius, 0.5 * cylinder.lz);
      bound.capsule = true;
      bound.half_length = 0.5 * cylinder.lz;
      bound.capsule_radius = cylinder.radius;
      return bound;
    }
    default: break;
  }
  if (geometry.getObjectType() == fcl::OT_BVH) {
    const auto& model = static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(geometry);
    Eigen::AlignedBox3d box;
    for (int v = 0; v < model.num_vertices; ++v) box.extend(model.vertices[v]);
    bound.center = box.center();
    bound.box = true;
    bound.box_center = box.center();
    bound.half = 0.5 * box.sizes();
    double farthest = 0;
    for (int v = 0; v < model.num_vertices; ++v) {
      farthest = std::max(farthest, (model.vertices[v] - bound.center).squaredNorm());
    }
    bound.radius = std::sqrt(farthest);
    return bound;
  }
  // Any other geometry: FCL's own bounding sphere of its local box.
  bound.center = geometry.aabb_center;
  bound.radius = geometry.aabb_radius;
  return bound;
}

struct Part {
  std::string body;  // robot link, tool link or world body name
  bool movable = false;  // world bodies: an `object`
  CollisionObjectPtr object;
  Eigen::Isometry3d X_LG;  // robot parts: in the robot link; tool parts: in the mount link
  int link = -1;       // robot link index that places the part (the mount link for the tool)
  bool tool = false;   // a tool link (rigid with the mount link)
  int graph_link = -1;  // index in the LinkGraph (robot and tool parts)
  LocalBound bound;    // in the geometry's frame
  Eigen::Vector3d center_L = Eigen::Vector3d::Zero();  // the bound's sphere in the placing link
  bool still = false;  // robot and tool parts that no configuration moves (placed once)
  // Robot and tool parts: the world bodies their reach over all configurations does not rule
  // out (every movable object among them), by index into `fixed`.
  std::vector<int> near_fixed;
};

// A part by reference in Check's passes: `moving[ref]` for ref >= 0, the held object for
// kAttached, `fixed[FixedIndex(ref)]` below that.
constexpr int kAttached = -1;
constexpr int FixedRef(int f) { return -2 - f; }
constexpr int FixedIndex(int ref) { return -2 - ref; }

// What FCL finds for a part that never moves and a world body that never moves: the same at
// every configuration, so asked once.
struct StillPair {
  bool known = false;
  bool collides = false;
  double depth = 0;
  bool has_distance = false;
  double distance = 0;
};

// One pair of Check's clearance pass: `order` is where the unfiltered pass visits it.
struct PairVisit {
  double lower_bound;
  std::size_t order;
  int a, b;
};

}  // namespace

struct CollisionWorld::Impl {
  const RobotModel& robot;
  Eigen::Isometry3d X_WB;
  const RobotModel* tool = nullptr;
  int mount_link = -1;
  Eigen::Isometry3d X_MTool = Eigen::Isometry3d::Identity();  // as built, for Clone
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

  // The prefilter (collision_prefilter.h) and what one Check has placed so far: parts are put
  // where FCL needs them only when a bound cannot prove them clear.
  bool prefilter = true;
  std::unique_ptr<LinkFrames> frames;
  std::vector<BodyBound> fixed_bounds;            // world bodies (the held one's is stale)
  mutable std::vector<BodyBound> moving_bounds;   // at the configuration of the last Check
  mutable std::vector<char> complete;             // per moving part: its box and capsule placed
  mutable BodyBound attached_bound;
  mutable std::vector<Eigen::Isometry3d> X_BL;    // RobotModel::LinkPoses, when needed
  mutable bool exact_poses = false;
  mutable std::vector<char> placed;               // per moving part, in this Check
  mutable bool attached_placed = false;
  // A Check that left the held object where it was: it is put at `last_q` when a query other
  // than Check reads its pose (the object is where the last Check saw it, as without the
  // prefilter).
  mutable bool attached_stale = false;
  mutable Eigen::VectorXd last_q;
  mutable std::vector<int> survivors;
  mutable std::vector<PairVisit> far_pairs;
  mutable std::vector<StillPair> still_pairs;  // [moving part * fixed.size() + world body]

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
    attached_stale = false;
  }

  // The prefilter's start of a Check: every bound at `q`, nothing placed for FCL yet.
  void PlaceBounds(const Eigen::VectorXd& q) const {
    frames->Update(q);
    // Spheres first: most pairs are apart by them, and the boxes and capsules cost a rotation
    // each (Complete).
    for (std::size_t i = 0; i < moving.size(); ++i) {
      const Part& part = moving[i];
      BodyBound& bound = moving_bounds[i];
      bound.center = frames->R_WL(part.link) * part.center_L + frames->p_WL(part.link);
      bound.radius = part.bound.radius;
      bound.box = bound.capsule = false;
    }
    std::fill(complete.begin(), complete.end(), 0);
    if (attached >= 0) {
      const Eigen::Matrix3d& R_WM = frames->R_WL(mount_link);
      attached_bound = PlaceBound(fixed[attached].bound, R_WM * X_MO.linear(),
                                  R_WM * X_MO.translation() + frames->p_WL(mount_link));
    }
    exact_poses = false;
    std::fill(placed.begin(), placed.end(), 0);
    attached_placed = false;
    attached_stale = attached >= 0;
    last_q = q;
  }
  // Puts a part where FCL needs it, with the same arithmetic as Place.
  void PlaceForFcl(int ref) const {
    if (ref < kAttached) return;  // a world body stays where it is
    if (!exact_poses) {
      X_BL = robot.LinkPoses(last_q);
      exact_poses = true;
    }
    if (ref == kAttached) {
      if (attached_placed) return;
      const Part& part = fixed[attached];
      part.object->setTransform(ToFcl(X_WB * X_BL[mount_link] * X_MO));
      part.object->computeAABB();
      attached_placed = true;
      attached_stale = false;
      return;
    }
    if (placed[ref]) return;
    const Part& part = moving[ref];
    if (part.still) return;
    const Eigen::Isometry3d X_WL = X_WB * X_BL[part.link];
    part.object->setTransform(ToFcl(X_WL * part.X_LG));
    part.object->computeAABB();
    placed[ref] = 1;
  }
  // Before a query reads the held object's pose: where the last Check put it.
  void RefreshAttached() const {
    if (!attached_stale || attached < 0) return;
    const Part& part = fixed[attached];
    part.object->setTransform(ToFcl(X_WB * robot.LinkPoses(last_q)[mount_link] * X_MO));
    part.object->computeAABB();
    attached_stale = false;
  }
  const Part& PartOf(int ref) const {
    if (ref >= 0) return moving[ref];
    return ref == kAttached ? fixed[attached] : fixed[FixedIndex(ref)];
  }
  // The box and capsule of a robot or tool part at this Check's configuration.
  void Complete(int ref) const {
    if (ref < 0 || complete[ref]) return;
    const Part& part = moving[ref];
    const Eigen::Matrix3d& R_WL = frames->R_WL(part.link);
    moving_bounds[ref] = PlaceBound(part.bound, R_WL * part.X_LG.linear(),
                                    R_WL * part.X_LG.translation() + frames->p_WL(part.link));
    complete[ref] = 1;
  }
  bool Apart(int a, int b) const {
    if (SpheresApart(BoundOfRef(a), BoundOfRef(b))) return true;
    if (ProvablyApart(BoundOfRef(a), BoundOfRef(b))) return true;
    if ((a < 0 || complete[a]) && (b < 0 || complete[b])) return false;
    Complete(a);
    Complete(b);
    return ProvablyApart(BoundOfRef(a), BoundOfRef(b));
  }
  const BodyBound& BoundOfRef(int ref) const {
    if (ref >= 0) return moving_bounds[ref];
    return ref == kAttached ? attached_bound : fixed_bounds[FixedIndex(ref)];
  }
  // The cached FCL answers for pair (a, b) when neither ever moves, else null.
  const StillPair* StillPairOf(int a, int b, bool with_distance) const {
    if (a < 0 || b >= kAttached || !moving[a].still) return nullptr;
    const int f = FixedIndex(b);
    const Part& pa = moving[a];
    const Part& pb = fixed[f];
    if (pb.movable) return nullptr;
    StillPair& pair = still_pairs[static_cast<std::size_t>(a) * fixed.size() + f];
    if (!pair.known) {
      fcl::CollisionRequestd request;
      fcl::CollisionResultd collision;
      pair.collides = fcl::collide(pa.object.get(), pb.object.get(), request, collision) > 0;
      if (pair.collides) pair.depth = PenetrationDepth(pa.object.get(), pb.object.get());
      pair.known = true;
    }
    if (with_distance && !pair.collides && !pair.has_distance) {
      fcl::DistanceRequestd request;
      fcl::DistanceResultd distance;
      fcl::distance(pa.object.get(), pb.object.get(), request, distance);
      pair.distance = distance.min_distance;
      pair.has_distance = true;
    }
    return &pair;
  }
  void UpdateFixedBound(std::size_t f) {
    const fcl::Transform3d& T = fixed[f].object->getTransform();
    fixed_bounds[f] = PlaceBound(fixed[f].bound, T.linear(), T.translation());
  }

  bool PairCheck(const Part& pa, const Part& pb, bool with_clearance, bool allow_contacts,
                 StateCheck& result) const;
  StateCheck CheckUnfiltered(const Eigen::VectorXd& q, bool with_clearance,
                             bool allow_contacts) const;
  StateCheck CheckFirstCollision(const Eigen::VectorXd& q, bool allow_contacts) const;
  StateCheck CheckWithClearance(const Eigen::VectorXd& q, bool allow_contacts) const;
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
  w.X_MTool = X_MTool;
  w.bodies = std::move(bodies);
  w.filters = std::move(filters);
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    for (const CollisionShape& shape : robot.links[l].shapes) {
      auto geometry = MakeGeometry(shape);
      if (!geometry) continue;
      w.moving.push_back({robot.links[l].name, false,
                          std::make_shared<fcl::CollisionObjectd>(geometry), shape.X_LG,
                          static_cast<int>(l), false, static_cast<int>(l), {}, {}, false, {}});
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
                            static_cast<int>(robot.links.size() + l), {}, {}, false, {}});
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
    w.fixed.push_back(
        {body.name, body.movable, object, Eigen::Isometry3d::Identity(), -1, false, -1, {}, {}, false, {}});
  }
  for (const Part& part : w.fixed) w.world->registerObject(part.object.get());
  w.world->setup();

  for (Part& part : w.moving) part.bound = BoundOf(*part.object->collisionGeometry());
  for (Part& part : w.fixed) part.bound = BoundOf(*part.object->collisionGeometry());
  w.fixed_bounds.resize(w.fixed.size());
  for (std::size_t f = 0; f < w.fixed.size(); ++f) w.UpdateFixedBound(f);
  w.frames = std::make_unique<LinkFrames>(robot, X_WB);
  w.moving_bounds.resize(w.moving.size());
  w.complete.assign(w.moving.size(), 0);
  for (Part& part : w.moving) part.center_L = part.X_LG * part.bound.center;
  w.placed.assign(w.moving.size(), 0);
  w.still_pairs.resize(w.moving.size() * w.fixed.size());
  // Parts no joint moves are where FCL needs them once and for all, placed as Place places them.
  const std::vector<Eigen::Isometry3d> X_BL_any =
      robot.LinkPoses(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(robot.dof())));
  for (Part& part : w.moving) {
    part.still = !LinkMoves(robot, part.link);
    if (!part.still) continue;
    const Eigen::Isometry3d X_WL = X_WB * X_BL_any[part.link];
    part.object->setTransform(ToFcl(X_WL * part.X_LG));
    part.object->computeAABB();
  }
  // An obstacle out of a part's reach at every configuration is never asked about it (the
  // iiwa's base links never reach a post at arm's length); objects move, so they always are.
  for (Part& part : w.moving) {
    const BodyBound reach =
        ReachOf(robot, X_WB, part.link, part.X_LG * part.bound.center, part.bound.radius);
    for (std::size_t f = 0; f < w.fixed.size(); ++f) {
      if (w.fixed[f].movable || !(LowerBound(reach, w.fixed_bounds[f]) > kPrefilterMargin)) {
        part.near_fixed.push_back(static_cast<int>(f));
      }
    }
  }
}

CollisionWorld::~CollisionWorld() = default;

std::unique_ptr<CollisionWorld> CollisionWorld::Clone() const {
  const Impl& w = *impl_;
  auto copy = std::make_unique<CollisionWorld>(w.robot, w.X_WB, w.tool, w.mount_link, w.bodies,
                                               w.X_MTool, w.filters);
  copy->impl_->allowed = w.allowed;
  copy->impl_->prefilter = w.prefilter;
  return copy;
}

void CollisionWorld::SetAllowedContacts(std::set<std::pair<std::string, std::string>> allowed) {
  impl_->allowed = std::move(allowed);
}

void CollisionWorld::Attach(const std::string& name, const Eigen::Isometry3d& X_MO) {
  Impl& w = *impl_;
  if (w.attached >= 0) {
    // Set down where the last Check saw it.
    w.RefreshAttached();
    w.UpdateFixedBound(static_cast<std::size_t>(w.attached));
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
  w.UpdateFixedBound(static_cast<std::size_t>(index));
  if (index == w.attached) w.attached_stale = false;
  if (index != w.attached) w.world->update(part.object.get());
}

Eigen::Isometry3d CollisionWorld::BodyPose(const std::string& name) const {
  const Impl& w = *impl_;
  w.RefreshAttached();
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
  w.RefreshAttached();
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

// Returns true when the pair collides (and records it); touching within the contact tolerance
// is not a collision, and for a movable object it is a contact that has no clearance to keep.
bool CollisionWorld::Impl::PairCheck(const Part& pa, const Part& pb, bool with_clearance,
                                     bool allow_contacts, StateCheck& result) const {
  const Impl& w = *this;
  const Part* attached = w.attached >= 0 ? &w.fixed[w.attached] : nullptr;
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
}

// Every pair through FCL, as before the prefilter: the reference the prefiltered passes must
// agree with (tests/verification/collision_prefilter_test.cc) and the benchmarks' baseline.
StateCheck CollisionWorld::Impl::CheckUnfiltered(const Eigen::VectorXd& q, bool with_clearance,
                                                 bool allow_contacts) const {
  const Impl& w = *this;
  w.Place(q);
  StateCheck result;
  result.clearance = std::numeric_limits<double>::infinity();
  const Part* attached = w.attached >= 0 ? &w.fixed[w.attached] : nullptr;
  auto pair_check = [&](const Part& pa, const Part& pb) {
    return w.PairCheck(pa, pb, with_clearance, allow_contacts, result);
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

// The first collision in the unfiltered pass's order, visiting only the pairs the bounds cannot
// prove apart: a pair skipped here is one whose FCL check finds nothing, so the verdict and the
// pair reported are the same.
StateCheck CollisionWorld::Impl::CheckFirstCollision(const Eigen::VectorXd& q,
                                                     bool allow_contacts) const {
  const Impl& w = *this;
  w.PlaceBounds(q);
  StateCheck result;
  result.clearance = std::numeric_limits<double>::infinity();
  auto pair_check = [&](int a, int b) {
    w.PlaceForFcl(a);
    w.PlaceForFcl(b);
    return w.PairCheck(w.PartOf(a), w.PartOf(b), false, allow_contacts, result);
  };
  for (std::size_t i = 0; i < w.moving.size(); ++i) {
    const Part& part = w.moving[i];
    std::vector<int>& survivors = w.survivors;
    survivors.clear();
    for (int f : part.near_fixed) {
      if (f == w.attached || w.Apart(static_cast<int>(i), FixedRef(f))) continue;
      if (const StillPair* still = w.StillPairOf(static_cast<int>(i), FixedRef(f), false)) {
        if (!still->collides || still->depth <= w.filters.contact_tolerance) continue;
      }
      survivors.push_back(f);
    }
    if (survivors.empty()) continue;
    const int ref = static_cast<int>(i);
    w.PlaceForFcl(ref);
    // FCL's broad phase hands over only the bodies whose boxes overlap the part's.
    std::erase_if(survivors, [&](int f) {
      return !part.object->getAABB().overlap(w.fixed[f].object->getAABB());
    });
    if (survivors.size() == 1) {
      if (pair_check(ref, FixedRef(survivors[0]))) return result;
      continue;
    }
    if (survivors.empty()) continue;
    // Two or more candidates: the broad phase's order decides which collision is reported.
    struct Query {
      const fcl::CollisionObjectd* self;
      std::vector<fcl::CollisionObjectd*> found;
    } query{part.object.get(), {}};
    w.world->collide(part.object.get(), &query,
                     [](fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
                       auto* q = static_cast<Query*>(data);
                       q->found.push_back(a == q->self ? b : a);
                       return false;
                     });
    for (fcl::CollisionObjectd* object : query.found) {
      for (int f : survivors) {
        if (w.fixed[f].object.get() == object && pair_check(ref, FixedRef(f))) return result;
      }
    }
  }
  for (const auto& [a, b] : w.self_pairs) {
    if (w.Apart(a, b)) continue;
    w.PlaceForFcl(a);
    w.PlaceForFcl(b);
    if (!w.moving[a].object->getAABB().overlap(w.moving[b].object->getAABB())) continue;
    if (pair_check(a, b)) return result;
  }
  if (w.attached >= 0) {
    for (std::size_t f = 0; f < w.fixed.size(); ++f) {
      if (static_cast<int>(f) == w.attached) continue;
      if (w.Apart(kAttached, FixedRef(static_cast<int>(f)))) continue;
      if (pair_check(kAttached, FixedRef(static_cast<int>(f)))) return result;
    }
    for (std::size_t i = 0; i < w.moving.size(); ++i) {
      const Part& part = w.moving[i];
      if (part.tool) continue;  // held between the fingers
      if (part.link == w.mount_link) continue;
      if (w.Apart(kAttached, static_cast<int>(i))) continue;
      if (pair_check(kAttached, static_cast<int>(i))) return result;
    }
  }
  return result;
}

// The unfiltered pass's collision and clearance with fewer distance queries. Pairs the bounds
// cannot prove apart are checked in that pass's order (so the first collision is the same);
// the others cannot collide and only offer their distance, which is asked for nearest bound
// first, seeded with the nearest distance found so far (FCL then prunes everything farther),
// and not at all once a bound exceeds it. The nearest pair is the first in the unfiltered
// order among those at the smallest distance, as there.
StateCheck CollisionWorld::Impl::CheckWithClearance(const Eigen::VectorXd& q,
                                                    bool allow_contacts) const {
  const Impl& w = *this;
  w.PlaceBounds(q);
  StateCheck result;
  result.clearance = std::numeric_limits<double>::infinity();
  std::size_t nearest_order = std::numeric_limits<std::size_t>::max();
  auto offer = [&](double distance, std::size_t order, const Part& pa, const Part& pb) {
    if (distance < result.clearance || (distance == result.clearance && order < nearest_order)) {
      result.clearance = distance;
      nearest_order = order;
      result.closest_a = pa.body;
      result.closest_b = pb.body;
    }
  };
  auto touching_of = [&](const Part& pa, const Part& pb) {
    return w.filters.suction && (pa.movable || pb.movable) && (pa.tool || pb.tool)
               ? w.filters.suction_tolerance
               : w.filters.contact_tolerance;
  };
  // The distance of a pair that does not collide, offered as the unfiltered pass would.
  auto distance_of = [&](const Part& pa, const Part& pb, std::size_t order) {
    fcl::DistanceRequestd request;
    fcl::DistanceResultd distance;
    // FCL keeps the smaller of this and what it finds, and prunes what cannot be smaller; the
    // next number up lets a pair at exactly the nearest distance through, for the order.
    const bool seeded = result.clearance > 0 && std::isfinite(result.clearance);
    const double seed = std::nextafter(result.clearance, std::numeric_limits<double>::infinity());
    if (seeded) distance.min_distance = seed;
    fcl::distance(pa.object.get(), pb.object.get(), request, distance);
    if (seeded && !(distance.min_distance < seed)) return;  // no nearer than the nearest so far
    const bool object_pair = pa.movable || pb.movable;
    if (!(object_pair && distance.min_distance <= touching_of(pa, pb))) {
      offer(distance.min_distance, order, pa, pb);
    }
  };
  std::vector<PairVisit>& far = w.far_pairs;
  far.clear();
  std::size_t order = 0;
  auto visit = [&](int a, int b) {
    const Part& pa = w.PartOf(a);
    const Part& pb = w.PartOf(b);
    const std::size_t at = order++;
    if (allow_contacts && w.Allowed(pa.body, pb.body)) return;
    if (w.Ignored(pa.body, pb.body)) return;
    if (const StillPair* still = w.StillPairOf(a, b, true)) {
      // Neither body is an object: a touch keeps no clearance, as in the visit below.
      if (!still->collides) {
        offer(still->distance, at, pa, pb);
      } else if (still->depth > w.filters.contact_tolerance) {
        if (!result.in_collision) {
          result.in_collision = true;
          result.body_a = pa.body;
          result.body_b = pb.body;
          result.self_collision = false;
          result.penetration = still->depth;
        }
      } else {
        offer(0, at, pa, pb);
      }
      return;
    }
    w.Complete(a);
    w.Complete(b);
    const double lower_bound = LowerBound(w.BoundOfRef(a), w.BoundOfRef(b));
    if (lower_bound > kPrefilterMargin) {
      far.push_back({lower_bound, at, a, b});
      return;
    }
    w.PlaceForFcl(a);
    w.PlaceForFcl(b);
    fcl::CollisionRequestd request;
    fcl::CollisionResultd collision;
    if (fcl::collide(pa.object.get(), pb.object.get(), request, collision) > 0) {
      const double depth = PenetrationDepth(pa.object.get(), pb.object.get());
      if (depth > touching_of(pa, pb)) {
        if (!result.in_collision) {
          result.in_collision = true;
          result.body_a = pa.body;
          result.body_b = pb.body;
          result.self_collision = a != kAttached && b != kAttached && pa.link >= 0 && pb.link >= 0;
          result.penetration = depth;
        }
      } else if (!pa.movable && !pb.movable) {
        offer(0, at, pa, pb);
      }
      return;
    }
    distance_of(pa, pb, at);
  };
  for (std::size_t i = 0; i < w.moving.size(); ++i) {
    for (std::size_t f = 0; f < w.fixed.size(); ++f) {
      if (static_cast<int>(f) != w.attached) visit(static_cast<int>(i), FixedRef(static_cast<int>(f)));
    }
  }
  for (const auto& [a, b] : w.self_pairs) visit(a, b);
  if (w.attached >= 0) {
    for (std::size_t f = 0; f < w.fixed.size(); ++f) {
      if (static_cast<int>(f) != w.attached) visit(kAttached, FixedRef(static_cast<int>(f)));
    }
    for (std::size_t i = 0; i < w.moving.size(); ++i) {
      if (w.moving[i].tool || w.moving[i].link == w.mount_link) continue;
      visit(kAttached, static_cast<int>(i));
    }
  }
  std::sort(far.begin(), far.end(), [](const PairVisit& x, const PairVisit& y) {
    return x.lower_bound < y.lower_bound || (x.lower_bound == y.lower_bound && x.order < y.order);
  });
  for (const PairVisit& pair : far) {
    // Bounds are sorted: this pair and every later one are farther than the nearest found.
    if (pair.lower_bound - kPrefilterMargin > result.clearance) break;
    w.PlaceForFcl(pair.a);
    w.PlaceForFcl(pair.b);
    distance_of(w.PartOf(pair.a), w.PartOf(pair.b), pair.order);
  }
  return result;
}

StateCheck CollisionWorld::Check(const Eigen::VectorXd& q, bool with_clearance,
                                 bool allow_contacts) const {
  const Impl& w = *impl_;
  if (!w.prefilter) return w.CheckUnfiltered(q, with_clearance, allow_contacts);
  return with_clearance ? w.CheckWithClearance(q, allow_contacts)
                        : w.CheckFirstCollision(q, allow_contacts);
}

void CollisionWorld::set_prefilter(bool enabled) { impl_->prefilter = enabled; }

bool CollisionWorld::has_grasp_zone() const {
  return impl_->grasp_zone.has_value() || impl_->filters.suction;
}

std::vector<std::string> CollisionWorld::ObjectsInGraspZone(const Eigen::VectorXd& q) const {
  const Impl& w = *impl_;
  std::vector<std::string> found;
  if (!w.grasp_zone) return found;
  w.RefreshAttached();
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
  w.RefreshAttached();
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
  w.RefreshAttached();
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

// The same pairs, filters and tolerances as Check, so that a distance-based check of a motion
// judges exactly what the sampled one does.
CollisionWorld::CheckedPairs CollisionWorld::PairsChecked(bool allow_contacts) const {
  const Impl& w = *impl_;
  CheckedPairs checked;
  for (const Part& part : w.moving) {
    checked.parts.push_back({part.object.get(), &part.body, part.link, part.X_LG});
  }
  const std::size_t first_fixed = checked.parts.size();
  for (std::size_t i = 0; i < w.fixed.size(); ++i) {
    const bool held = static_cast<int>(i) == w.attached;
    checked.parts.push_back({w.fixed[i].object.get(), &w.fixed[i].body, held ? w.mount_link : -1,
                             held ? w.X_MO : Eigen::Isometry3d::Identity()});
  }
  auto add = [&](std::size_t a, const Part& pa, std::size_t b, const Part& pb) {
    if (allow_contacts && w.Allowed(pa.body, pb.body)) return;
    if (w.Ignored(pa.body, pb.body)) return;
    const bool suction_pair = w.filters.suction && (pa.movable || pb.movable) && (pa.tool || pb.tool);
    checked.pairs.push_back(
        {a, b, suction_pair ? w.filters.suction_tolerance : w.filters.contact_tolerance});
  };
  for (std::size_t m = 0; m < w.moving.size(); ++m) {
    for (std::size_t f = 0; f < w.fixed.size(); ++f) {
      if (static_cast<int>(f) != w.attached) add(m, w.moving[m], first_fixed + f, w.fixed[f]);
    }
  }
  for (const auto& [a, b] : w.self_pairs) {
    add(static_cast<std::size_t>(a), w.moving[a], static_cast<std::size_t>(b), w.moving[b]);
  }
  if (w.attached >= 0) {
    const std::size_t held = first_fixed + static_cast<std::size_t>(w.attached);
    const Part& attached = w.fixed[w.attached];
    for (std::size_t f = 0; f < w.fixed.size(); ++f) {
      if (static_cast<int>(f) != w.attached) add(held, attached, first_fixed + f, w.fixed[f]);
    }
    for (std::size_t m = 0; m < w.moving.size(); ++m) {
      if (w.moving[m].tool || w.moving[m].link == w.mount_link) continue;  // as in Check
      add(held, attached, m, w.moving[m]);
    }
  }
  return checked;
}

void CollisionWorld::Place(const Eigen::VectorXd& q) const { impl_->Place(q); }

}  // namespace lr::verification
