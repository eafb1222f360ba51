// Self-collision sampling: FCL geometry per link shape, seeded configurations of every moving
// joint, an AABB test per pair before the narrow phase, and threads over the samples.
#include "verification/internal/self_collision_sampler.h"

#include <fcl/fcl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "verification/internal/mesh.h"
#include "verification/internal/urdf_loader.h"

namespace lr::verification {
namespace {

using GeometryPtr = std::shared_ptr<fcl::CollisionGeometryd>;

// Contacts asked of FCL when it reports a collision, to find the deepest penetration: on the
// iiwa's link 5 cylinder against its 11k-triangle link 7 mesh, 8 or 64 contacts classify the
// same samples, while 64 take 1.8 times as long as one.
constexpr std::size_t kMaxContacts = 16;

// A triangle mesh as a bounding-volume hierarchy (OBB + RSS, as MoveIt builds them).
GeometryPtr MeshGeometry(const TriangleMesh& mesh) {
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const std::array<int, 3>& t : mesh.triangles) {
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                           static_cast<std::size_t>(t[2]));
  }
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  model->addSubModel(vertices, triangles);
  model->endModel();
  return model;
}

// One BVH per mesh, however many shapes use it.
using MeshGeometries = std::map<const TriangleMesh*, GeometryPtr>;

GeometryPtr MakeGeometry(const CollisionShape& shape, MeshGeometries& meshes) {
  switch (shape.kind) {
    case CollisionShape::Kind::kBox:
      return std::make_shared<fcl::Boxd>(shape.size.x(), shape.size.y(), shape.size.z());
    case CollisionShape::Kind::kCylinder:
      return std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
    case CollisionShape::Kind::kSphere:
      return std::make_shared<fcl::Sphered>(shape.radius);
    case CollisionShape::Kind::kMesh: {
      // LoadUrdf has read the mesh; a model built by hand names only the file.
      std::shared_ptr<const TriangleMesh> mesh = shape.mesh;
      if (!mesh && !shape.mesh_file.empty()) mesh = LoadMesh(shape.mesh_file, shape.scale).mesh;
      if (!mesh || mesh->triangles.empty()) return nullptr;
      auto [it, inserted] = meshes.try_emplace(mesh.get());
      if (inserted) it->second = MeshGeometry(*mesh);
      return it->second;
    }
  }
  return nullptr;
}

// splitmix64's finaliser: a well-mixed 64-bit word from any input.
std::uint64_t Mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// [0, 1) from the top 53 bits: the same on every standard library, unlike
// std::uniform_real_distribution.
double Unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

struct Aabb {
  Eigen::Vector3d lo, hi;
  bool Overlaps(const Aabb& other) const {
    return (lo.array() <= other.hi.array()).all() && (other.lo.array() <= hi.array()).all();
  }
  void Extend(const Aabb& other) {
    lo = lo.cwiseMin(other.lo);
    hi = hi.cwiseMax(other.hi);
  }
};

// One collision shape: placed by a robot link (a tool's shapes by the mount link).
struct Shape {
  GeometryPtr geometry;
  int frame = -1;                // robot link whose pose places the shape
  Eigen::Isometry3d X_FG;        // the shape in that link's frame
  Eigen::Vector3d center, half;  // the shape's own AABB, in its frame
};

// Where the shapes are at one configuration; one per thread.
struct Placed {
  std::vector<Eigen::Isometry3d> X_WG;  // per shape (world = robot root)
  std::vector<Aabb> shape_box;
  std::vector<Aabb> link_box;  // per graph link with geometry
};

}  // namespace

struct SelfCollisionSampler::Impl {
  RobotModel robot;  // every sampled joint is a degree of freedom, in `sampled` order
  std::unique_ptr<LinkGraph> graph;
  std::vector<int> sampled;
  std::vector<double> lower, upper;  // per sampled joint, the sampling range
  std::vector<Shape> shapes;
  std::vector<std::vector<int>> link_shapes;  // graph link -> shapes
  std::vector<LinkPair> pairs;
  unsigned threads = 1;

  Eigen::VectorXd Configuration(std::uint64_t seed, std::size_t index) const {
    std::mt19937_64 rng(Mix(Mix(seed) ^ static_cast<std::uint64_t>(index)));
    Eigen::VectorXd q(static_cast<Eigen::Index>(sampled.size()));
    for (std::size_t k = 0; k < sampled.size(); ++k) {
      q[static_cast<Eigen::Index>(k)] = lower[k] + Unit(rng) * (upper[k] - lower[k]);
    }
    return q;
  }

  // Places the shapes of `links` (graph links) at configuration `q`.
  void Place(const Eigen::VectorXd& q, const std::vector<int>& links, Placed& placed) const {
    const std::vector<Eigen::Isometry3d> X_WL = robot.LinkPoses(q);
    for (int link : links) {
      Aabb& box = placed.link_box[link];
      bool first = true;
      for (int s : link_shapes[link]) {
        const Shape& shape = shapes[s];
        const Eigen::Isometry3d X_WG = X_WL[shape.frame] * shape.X_FG;
        const Eigen::Vector3d center = X_WG * shape.center;
        const Eigen::Vector3d half = X_WG.linear().cwiseAbs() * shape.half;
        placed.X_WG[s] = X_WG;
        placed.shape_box[s] = {center - half, center + half};
        if (first) {
          box = placed.shape_box[s];
        } else {
          box.Extend(placed.shape_box[s]);
        }
        first = false;
      }
    }
  }

  bool ShapesCollide(int a, int b, const Placed& placed) const {
    if (!placed.shape_box[a].Overlaps(placed.shape_box[b])) return false;
    auto transform = [&](int s) {
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.linear() = placed.X_WG[s].linear();
      T.translation() = placed.X_WG[s].translation();
      return T;
    };
    const fcl::Transform3d Ta = transform(a), Tb = transform(b);
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(shapes[a].geometry.get(), Ta, shapes[b].geometry.get(), Tb, request, result);
    if (!result.isCollision()) return false;
    // Touching is not colliding: only a penetration deeper than the tolerance counts.
    request.enable_contact = true;
    request.num_max_contacts = kMaxContacts;
    result.clear();
    fcl::collide(shapes[a].geometry.get(), Ta, shapes[b].geometry.get(), Tb, request, result);
    if (result.numContacts() == 0) return result.isCollision();
    double deepest = 0;
    for (std::size_t c = 0; c < result.numContacts(); ++c) {
      deepest = std::max(deepest, result.getContact(c).penetration_depth);
    }
    return deepest > kContactTolerance;
  }

  bool PairCollides(const LinkPair& pair, const Placed& placed) const {
    if (!placed.link_box[pair.link_a].Overlaps(placed.link_box[pair.link_b])) return false;
    for (int a : link_shapes[pair.link_a]) {
      for (int b : link_shapes[pair.link_b]) {
        if (ShapesCollide(a, b, placed)) return true;
      }
    }
    return false;
  }

  Placed MakePlaced() const {
    return {std::vector<Eigen::Isometry3d>(shapes.size()), std::vector<Aabb>(shapes.size()),
            std::vector<Aabb>(link_shapes.size())};
  }

  static std::vector<int> LinksOf(const std::vector<LinkPair>& of) {
    std::vector<int> links;
    for (const LinkPair& pair : of) {
      links.push_back(pair.link_a);
      links.push_back(pair.link_b);
    }
    std::sort(links.begin(), links.end());
    links.erase(std::unique(links.begin(), links.end()), links.end());
    return links;
  }

  // Per pair of `of`, the samples 0 … samples-1 of `seed` in which it collides. Each thread
  // takes one contiguous block of samples; the sums do not depend on the split.
  std::vector<std::size_t> Count(const std::vector<LinkPair>& of, std::size_t samples,
                                 std::uint64_t seed) const {
    const std::vector<int> links = LinksOf(of);
    const std::size_t workers = std::max<std::size_t>(1, std::min<std::size_t>(threads, samples));
    std::vector<std::vector<std::size_t>> counts(workers, std::vector<std::size_t>(of.size(), 0));
    auto work = [&](std::size_t worker) {
      Placed placed = MakePlaced();
      const std::size_t begin = samples * worker / workers;
      const std::size_t end = samples * (worker + 1) / workers;
      for (std::size_t index = begin; index < end; ++index) {
        Place(Configuration(seed, index), links, placed);
        for (std::size_t p = 0; p < of.size(); ++p) {
          if (PairCollides(of[p], placed)) ++counts[worker][p];
        }
      }
    };
    std::vector<std::thread> pool;
    for (std::size_t worker = 1; worker < workers; ++worker) pool.emplace_back(work, worker);
    work(0);
    for (std::thread& thread : pool) thread.join();
    std::vector<std::size_t> total(of.size(), 0);
    for (const std::vector<std::size_t>& part : counts) {
      for (std::size_t p = 0; p < of.size(); ++p) total[p] += part[p];
    }
    return total;
  }
};

SelfCollisionSampler::SelfCollisionSampler(const RobotModel& robot, const RobotModel* tool,
                                           int mount_link, const Eigen::Isometry3d& X_MountTool,
                                           unsigned threads)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  if (tool != nullptr && (mount_link < 0 || mount_link >= static_cast<int>(robot.links.size()))) {
    throw std::invalid_argument("SelfCollisionSampler: the tool's mount link is no robot link");
  }
  s.robot = robot;
  s.robot.dof_joints.clear();
  for (std::size_t j = 0; j < s.robot.joints.size(); ++j) {
    Joint& joint = s.robot.joints[j];
    joint.dof = -1;
    if (!joint.moving() || joint.mimic >= 0) continue;
    joint.dof = static_cast<int>(s.sampled.size());
    s.sampled.push_back(static_cast<int>(j));
    s.robot.dof_joints.push_back(static_cast<int>(j));
    const bool finite = joint.bounded() && std::isfinite(joint.lower) &&
                        std::isfinite(joint.upper) && joint.lower <= joint.upper;
    s.lower.push_back(finite ? joint.lower : -std::numbers::pi);
    s.upper.push_back(finite ? joint.upper : std::numbers::pi);
  }
  s.graph = std::make_unique<LinkGraph>(robot, tool, tool != nullptr ? mount_link : -1);
  s.threads = threads != 0 ? threads : std::max(1u, std::thread::hardware_concurrency());

  MeshGeometries meshes;
  s.link_shapes.resize(s.graph->link_count());
  auto add_shapes = [&](const Link& link, int graph_link, int frame,
                        const Eigen::Isometry3d& X_FL) {
    for (const CollisionShape& shape : link.shapes) {
      GeometryPtr geometry = MakeGeometry(shape, meshes);
      if (!geometry) continue;
      geometry->computeLocalAABB();
      const fcl::AABBd& box = geometry->aabb_local;
      s.link_shapes[graph_link].push_back(static_cast<int>(s.shapes.size()));
      s.shapes.push_back({geometry, frame, X_FL * shape.X_LG, 0.5 * (box.min_ + box.max_),
                          0.5 * (box.max_ - box.min_)});
    }
  };
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    add_shapes(robot.links[l], static_cast<int>(l), static_cast<int>(l),
               Eigen::Isometry3d::Identity());
  }
  if (tool != nullptr) {
    const std::vector<Eigen::Isometry3d> X_ToolL =
        tool->LinkPoses(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(tool->dof())));
    const Eigen::Isometry3d X_ToolRoot_inv = X_ToolL[tool->root_link].inverse();
    for (std::size_t l = 0; l < tool->links.size(); ++l) {
      add_shapes(tool->links[l], static_cast<int>(robot.links.size() + l), mount_link,
                 X_MountTool * X_ToolRoot_inv * X_ToolL[l]);
    }
  }
  // Pairs on different rigid bodies that are not adjacent; links whose meshes could not be
  // read count as without geometry.
  const int links = static_cast<int>(s.graph->link_count());
  for (int a = 0; a < links; ++a) {
    for (int b = a + 1; b < links; ++b) {
      if (s.link_shapes[a].empty() || s.link_shapes[b].empty()) continue;
      if (s.graph->rigid_body(a) == s.graph->rigid_body(b) || s.graph->Adjacent(a, b)) continue;
      s.pairs.push_back({a, b});
    }
  }
}

SelfCollisionSampler::~SelfCollisionSampler() = default;

const LinkGraph& SelfCollisionSampler::graph() const { return *impl_->graph; }
const std::vector<LinkPair>& SelfCollisionSampler::pairs() const { return impl_->pairs; }
const std::vector<int>& SelfCollisionSampler::sampled_joints() const { return impl_->sampled; }

std::vector<double> SelfCollisionSampler::Configuration(std::uint64_t seed,
                                                        std::size_t index) const {
  const Eigen::VectorXd q = impl_->Configuration(seed, index);
  return {q.data(), q.data() + q.size()};
}

std::vector<std::size_t> SelfCollisionSampler::Sample(std::size_t samples,
                                                      std::uint64_t seed) const {
  return impl_->Count(impl_->pairs, samples, seed);
}

std::vector<bool> SelfCollisionSampler::CollidesAtZero() const {
  const Impl& s = *impl_;
  Eigen::VectorXd q(static_cast<Eigen::Index>(s.sampled.size()));
  for (std::size_t k = 0; k < s.sampled.size(); ++k) {
    q[static_cast<Eigen::Index>(k)] = std::clamp(0.0, s.lower[k], s.upper[k]);
  }
  Placed placed = s.MakePlaced();
  s.Place(q, Impl::LinksOf(s.pairs), placed);
  std::vector<bool> collides;
  for (const LinkPair& pair : s.pairs) collides.push_back(s.PairCollides(pair, placed));
  return collides;
}

double SelfCollisionSampler::PairCollisionRate(const std::string& link_a, const std::string& link_b,
                                               std::size_t samples, std::uint64_t seed) const {
  const int a = impl_->graph->Find(link_a), b = impl_->graph->Find(link_b);
  if (a < 0 || b < 0) {
    throw std::invalid_argument("SelfCollisionSampler::PairCollisionRate: no link `" +
                                (a < 0 ? link_a : link_b) + "`");
  }
  if (samples == 0) {
    throw std::invalid_argument("SelfCollisionSampler::PairCollisionRate: samples is 0");
  }
  if (a == b || impl_->link_shapes[a].empty() || impl_->link_shapes[b].empty()) return 0;
  const std::vector<std::size_t> count =
      impl_->Count({LinkPair{std::min(a, b), std::max(a, b)}}, samples, seed);
  return static_cast<double>(count[0]) / static_cast<double>(samples);
}

CollisionMatrix ClassifyPairs(const SelfCollisionSampler& sampler, std::size_t samples,
                              std::uint64_t seed) {
  if (samples == 0) throw std::invalid_argument("ClassifyPairs: samples is 0");
  const LinkGraph& graph = sampler.graph();
  const std::vector<LinkPair>& sampled = sampler.pairs();
  const std::vector<std::size_t> collisions = sampler.Sample(samples, seed);
  const std::vector<bool> at_zero = sampler.CollidesAtZero();
  CollisionMatrix matrix;
  matrix.samples = samples;
  matrix.seed = seed;
  matrix.sampled_pairs = sampled.size();
  // Links with geometry: those with at least one shape the sampler could build, or on a
  // sampled pair; a link whose every mesh failed to load has none.
  std::vector<int> with_geometry;
  for (int l = 0; l < static_cast<int>(graph.link_count()); ++l) {
    if (graph.has_geometry(l)) with_geometry.push_back(l);
  }
  matrix.links_with_geometry = with_geometry.size();
  std::size_t next = 0;  // `sampled` is ordered like the loops below
  for (std::size_t i = 0; i < with_geometry.size(); ++i) {
    for (std::size_t j = i + 1; j < with_geometry.size(); ++j) {
      const int a = with_geometry[i], b = with_geometry[j];
      ClassifiedPair pair{graph.name(a), graph.name(b), PairReason::kAdjacent, 0};
      if (pair.link_b < pair.link_a) std::swap(pair.link_a, pair.link_b);
      while (next < sampled.size() && (sampled[next].link_a < a ||
                                       (sampled[next].link_a == a && sampled[next].link_b < b))) {
        ++next;
      }
      if (next < sampled.size() && sampled[next].link_a == a && sampled[next].link_b == b) {
        const std::size_t count = collisions[next];
        pair.collisions = count;
        if (count * 100 >= 95 * samples) {
          pair.reason = PairReason::kAlways;
        } else if (at_zero[next]) {
          pair.reason = PairReason::kDefault;
        } else if (count == 0) {
          pair.reason = PairReason::kNever;
        } else {
          pair.reason = PairReason::kChecked;
        }
      } else if (graph.rigid_body(a) != graph.rigid_body(b) && !graph.Adjacent(a, b)) {
        continue;  // a link whose geometry could not be built: nothing to say about the pair
      }
      matrix.pairs.push_back(std::move(pair));
    }
  }
  std::sort(matrix.pairs.begin(), matrix.pairs.end(),
            [](const ClassifiedPair& x, const ClassifiedPair& y) {
              return std::tie(x.link_a, x.link_b) < std::tie(y.link_a, y.link_b);
            });
  return matrix;
}

}  // namespace lr::verification

namespace lr {

std::optional<CollisionMatrix> ComputeCollisionMatrix(const CollisionMatrixOptions& options,
                                                      SourceManager& sources,
                                                      DiagnosticSink& sink) {
  using namespace verification;
  if (options.samples == 0) throw std::invalid_argument("ComputeCollisionMatrix: samples is 0");
  // No chain: every moving joint is sampled, so a robot with several moving leaves (an arm with
  // a hand) loads as it is.
  UrdfOptions urdf;
  urdf.chain = false;
  urdf.packages = options.packages;
  const std::optional<RobotModel> robot = LoadUrdf(options.robot_urdf, urdf, sources, sink, Span{});
  if (!robot) return std::nullopt;
  std::optional<RobotModel> tool;
  int mount = -1;
  if (!options.tool_urdf.empty()) {
    tool = LoadUrdf(options.tool_urdf, urdf, sources, sink, Span{});
    if (!tool) return std::nullopt;
    mount = robot->FindLink(options.mount_link);
    if (mount < 0) {
      Diagnostic& d = sink.Report(Code::LR610, Span{robot->file_id, 0, 0},
                                  "robot `" + robot->name + "` has no link `" + options.mount_link +
                                      "` to mount the tool on");
      std::vector<std::string> links;
      for (const Link& link : robot->links) links.push_back(link.name);
      d.notes.push_back({"its links are " + detail::ListNames(links), Span{}});
      const std::string close = detail::ClosestName(options.mount_link, links);
      d.help = close.empty() ? "give `--mount` one of the robot's links"
                             : "did you mean `--mount " + close + "`?";
      return std::nullopt;
    }
    for (const Link& link : tool->links) {
      if (robot->FindLink(link.name) < 0) continue;
      Diagnostic& d = sink.Report(Code::LR610, Span{tool->file_id, link.offset, link.offset},
                                  "tool `" + tool->name + "` and robot `" + robot->name +
                                      "` both have a link `" + link.name +
                                      "`; the collision matrix names links");
      d.help = "rename the link in one of the descriptions";
      return std::nullopt;
    }
  }
  const SelfCollisionSampler sampler(*robot, tool ? &*tool : nullptr, mount,
                                     Eigen::Isometry3d::Identity(), options.threads);
  CollisionMatrix matrix = ClassifyPairs(sampler, options.samples, options.seed);
  matrix.robot_name = robot->name;
  return matrix;
}

}  // namespace lr
