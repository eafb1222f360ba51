#include "verification/kinematic_cell.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "verification/internal/kinematic_cell_jobs.h"
#include "verification/internal/motion.h"
#include "verification/internal/self_collision_sampler.h"
#include "verification/internal/workcell_world.h"

namespace lr {
namespace {

using verification::MotionCheck;

Eigen::VectorXd ToEigen(const Joints& q) {
  return Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
}

Joints FromEigen(const Eigen::VectorXd& q) { return Joints(q.data(), q.data() + q.size()); }

Placement ToPlacement(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond r(X.linear());
  r.normalize();
  // One sign for each rotation, so that equal placements compare equal.
  if (r.w() < 0) r.coeffs() = -r.coeffs();
  Placement p;
  p.position = {X.translation().x(), X.translation().y(), X.translation().z()};
  p.rotation = {r.w(), r.x(), r.y(), r.z()};
  return p;
}

Eigen::Isometry3d FromPlacement(const Placement& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position[0], p.position[1], p.position[2]);
  X.linear() = Eigen::Quaterniond(p.rotation[0], p.rotation[1], p.rotation[2], p.rotation[3])
                   .normalized()
                   .toRotationMatrix();
  return X;
}

MotionResult FromCheck(const MotionCheck& check) {
  MotionResult result;
  result.verdict = static_cast<MotionResult::Verdict>(check.verdict);
  result.fraction = check.fraction;
  result.body_a = check.body_a;
  result.body_b = check.body_b;
  result.detail = check.detail;
  result.samples = check.samples;
  result.q_end = FromEigen(check.q_end);
  result.stopped = check.stopped;
  result.stop_reason = check.stop_reason;
  for (const Eigen::VectorXd& q : check.path) result.path.push_back(FromEigen(q));
  return result;
}

// The oriented bounding box of a primitive placed at `X_WG`; false for a mesh.
bool BoxCorners(const verification::CollisionShape& shape, const Eigen::Isometry3d& X_WG,
                std::array<std::array<double, 3>, 8>& corners) {
  using Kind = verification::CollisionShape::Kind;
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (shape.kind) {
    case Kind::kBox: half = shape.size / 2; break;
    case Kind::kCylinder: half = {shape.radius, shape.radius, shape.length / 2}; break;
    case Kind::kSphere: half = Eigen::Vector3d::Constant(shape.radius); break;
    case Kind::kMesh: return false;
  }
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d local((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(),
                                (c & 4 ? 1 : -1) * half.z());
    const Eigen::Vector3d p = X_WG * local;
    corners[c] = {p.x(), p.y(), p.z()};
  }
  return true;
}

}  // namespace

namespace verification {

std::vector<std::uint64_t> BitsOf(const Joints& q) {
  std::vector<std::uint64_t> bits;
  bits.reserve(q.size());
  for (double v : q) bits.push_back(std::bit_cast<std::uint64_t>(v));
  return bits;
}

std::size_t CoreCount() {
  static const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  return cores;
}

}  // namespace verification

using verification::BitsOf;
using verification::CoreCount;

std::unique_ptr<KinematicCell> KinematicCell::Build(const WorkcellValue& workcell,
                                                    SourceManager& sources, DiagnosticSink& sink,
                                                    const VerifyOptions& options) {
  std::unique_ptr<KinematicCell> cell(new KinematicCell());
  cell->options_ = options;
  cell->jobs_ = options.jobs != 0 ? options.jobs : CoreCount();
  cell->cell_ = verification::BuildCell(workcell, sources, sink, options);
  for (const auto& [name, X_WO] : cell->cell_->objects) cell->object_names_.push_back(name);
  if (cell->usable()) {
    cell->applied_ = cell->InitialLayout();
    cell->SolveCartesianHome(sink);
    verification::AddNamedStates(*cell->cell_);
  }
  return cell;
}

// A Cartesian `home` is solved once, as the pose table solves a Cartesian pose in a cell without
// a joint `home`: IK from zero joints (clamped into the limits), or from its `near`, preferring a
// collision-free solution in the cell as the workcell lays it out. Deterministic (the IK is).
// Without a solution it is LR601 at the pose, and runs start in no known configuration.
void KinematicCell::SolveCartesianHome(DiagnosticSink& sink) {
  if (!cell_->cartesian_home) return;
  const PoseId home = *cell_->cartesian_home;
  const PoseSolution solution = Solve(home, Joints(dof(), 0.0), InitialLayout());
  verification::TaughtPose& taught = cell_->poses[IndexOf(home)];
  if (!solution.reachable) {
    Diagnostic& d = sink.Report(Code::LR601, taught.span,
                                "taught pose `home`, where every run starts, is unreachable: " +
                                    solution.why);
    d.help = "teach `home` where the arm reaches it, or as joints: `pose home joints (…);`";
    taught.failed = true;
    return;
  }
  cell_->home = ToEigen(solution.q);
  cell_->has_home = true;
  cell_->home_solved = true;
}

KinematicCell::~KinematicCell() = default;

bool KinematicCell::usable() const { return cell_ && cell_->world != nullptr; }
const WorkcellValue& KinematicCell::workcell() const { return cell_->workcell; }
std::size_t KinematicCell::dof() const { return cell_->kinematics->dof(); }

std::vector<std::string> KinematicCell::joint_names() const {
  std::vector<std::string> names;
  const auto& robot = cell_->kinematics->robot();
  for (int joint : robot.dof_joints) names.push_back(robot.joints[joint].name);
  return names;
}

std::optional<Joints> KinematicCell::home() const {
  if (!cell_->has_home) return std::nullopt;
  return FromEigen(cell_->home);
}

std::string KinematicCell::DeviceOf(const InterfaceSymbol& interface) const {
  for (const std::string& name : {interface.qualified_name, interface.decl->name.name}) {
    if (auto it = cell_->binds.find(name); it != cell_->binds.end()) return it->second;
  }
  return {};
}

const std::string& KinematicCell::robot_name() const { return cell_->robot_name; }
const std::string& KinematicCell::tool_name() const { return cell_->tool_name; }

std::optional<PoseId> KinematicCell::FindPose(std::string_view name) const {
  auto it = cell_->pose_ids.find(name);
  if (it == cell_->pose_ids.end()) return std::nullopt;
  return it->second;
}

const std::string& KinematicCell::PoseName(PoseId pose) const {
  return cell_->poses.at(IndexOf(pose)).name;
}

bool KinematicCell::HasPose(PoseId pose) const { return cell_->poses.at(IndexOf(pose)).usable; }
bool KinematicCell::HasPose(std::string_view name) const {
  const verification::TaughtPose* taught = cell_->Find(name);
  return taught != nullptr && taught->usable;
}

bool KinematicCell::PoseFailed(PoseId pose) const { return cell_->poses.at(IndexOf(pose)).failed; }
bool KinematicCell::PoseFailed(std::string_view name) const {
  const verification::TaughtPose* taught = cell_->Find(name);
  return taught != nullptr && taught->failed;
}

Span KinematicCell::PoseSpan(PoseId pose) const { return cell_->poses.at(IndexOf(pose)).span; }
Span KinematicCell::PoseSpan(std::string_view name) const {
  const verification::TaughtPose* taught = cell_->Find(name);
  return taught == nullptr ? Span{} : taught->span;
}

KinematicCell::PoseSolution KinematicCell::Solve(std::string_view pose, const Joints& q_from,
                                                 const ObjectLayout& layout) {
  const std::optional<PoseId> id = FindPose(pose);
  if (!id || !HasPose(*id)) {
    PoseSolution solution;
    solution.why = "the workcell teaches no pose `" + std::string(pose) + "`";
    return solution;
  }
  return Solve(*id, q_from, layout);
}

KinematicCell::PoseSolution KinematicCell::Solve(PoseId pose, const Joints& q_from,
                                                 const ObjectLayout& layout) {
  const verification::TaughtPose& taught = cell_->poses.at(IndexOf(pose));
  if (!taught.usable) {
    throw std::invalid_argument("KinematicCell::Solve: pose `" + taught.name +
                                "` cannot be used (HasPose is false)");
  }
  auto& solved = solutions_[SolutionKey(pose, q_from)];
  for (KeptSolution& kept : solved) {
    if (kept.layout == layout) {
      // A prefetched answer counts as solved here, where the sequential run solves it.
      ++(kept.prefetched ? solve_stats_.solved : solve_stats_.reused);
      kept.prefetched = false;
      return kept.solution;
    }
  }
  ++solve_stats_.solved;
  solved.push_back({layout, SolveUncached(pose, q_from, layout), false});
  return solved.back().solution;
}

std::pair<PoseId, std::vector<std::uint64_t>> KinematicCell::SolutionKey(
    PoseId pose, const Joints& q_from) const {
  // A joint pose, and a Cartesian one with `near`, does not depend on where the robot comes
  // from.
  const verification::TaughtPose& taught = cell_->poses.at(IndexOf(pose));
  const bool from_matters = !taught.joints && !taught.near;
  return {pose, from_matters ? BitsOf(q_from) : std::vector<std::uint64_t>{}};
}

KinematicCell::PoseSolution KinematicCell::SolveUncached(PoseId pose, const Joints& q_from,
                                                         const ObjectLayout& layout) {
  PoseSolution solution;
  Apply(layout);
  const auto& kin = *cell_->kinematics;
  const verification::TaughtPose& taught = cell_->poses[IndexOf(pose)];
  if (taught.joints) {
    for (Eigen::Index j = 0; j < taught.q.size(); ++j) {
      if (taught.q[j] < kin.lower()[j] - 1e-9 || taught.q[j] > kin.upper()[j] + 1e-9) {
        solution.why = "it is outside the joint limits";
        return solution;
      }
    }
    solution.reachable = true;
    solution.q = FromEigen(taught.q);
    solution.collision_free = cell_->world->Free(taught.q);
    return solution;
  }
  // `near (…)` fixes the branch: the solution closest to those joints, wherever the robot comes
  // from.
  const Eigen::VectorXd from = taught.near ? *taught.near : ToEigen(q_from);
  bool accepted = false;
  const auto verdict = kin.Solve(
      taught.X_WT, from, [&](const Eigen::VectorXd& q) { return cell_->world->Free(q); },
      &accepted);
  if (const auto* unreachable = std::get_if<verification::Unreachable>(&verdict)) {
    solution.why = unreachable->detail;
    return solution;
  }
  solution.reachable = true;
  solution.collision_free = accepted;
  solution.q = FromEigen(std::get<verification::Reachable>(verdict).q);
  return solution;
}

std::vector<KinematicCell::TightJoint> KinematicCell::TightJoints(const Joints& q) const {
  std::vector<TightJoint> tight;
  const auto& kin = *cell_->kinematics;
  for (std::size_t j = 0; j < q.size() && j < kin.dof(); ++j) {
    const auto index = static_cast<Eigen::Index>(j);
    const double margin = kin.Margin(index, q[j]);
    if (margin >= options_.joint_limit_margin) continue;
    const bool lower = q[j] - kin.lower()[index] < kin.upper()[index] - q[j];
    tight.push_back({kin.robot().joints[kin.robot().dof_joints[j]].name, margin,
                     lower ? kin.lower()[index] : kin.upper()[index]});
  }
  return tight;
}

Placement KinematicCell::Tcp(const Joints& q) const {
  return ToPlacement(cell_->kinematics->X_WT(ToEigen(q)));
}

bool KinematicCell::AtPose(const Joints& q, PoseId pose) const {
  const verification::TaughtPose& taught = cell_->poses.at(IndexOf(pose));
  const auto& kin = *cell_->kinematics;
  const Eigen::Isometry3d target = taught.joints ? kin.X_WT(taught.q) : taught.X_WT;
  const Eigen::Isometry3d here = kin.X_WT(ToEigen(q));
  const double distance = (target.translation() - here.translation()).norm();
  const double angle = Eigen::AngleAxisd(target.linear().transpose() * here.linear()).angle();
  return distance <= 1e-4 + 1e-9 && angle <= 0.01 * M_PI / 180 + 1e-9;
}

ObjectLayout KinematicCell::InitialLayout() const {
  ObjectLayout layout;
  for (const auto& [name, X_WO] : cell_->objects) layout.poses.push_back(ToPlacement(X_WO));
  return layout;
}

bool KinematicCell::has_grasp_zone() const { return cell_->world->has_grasp_zone(); }
bool KinematicCell::suction() const { return cell_->suction; }

int KinematicCell::ObjectInGraspZone(const Joints& q, const ObjectLayout& layout) {
  Apply(layout);
  const Eigen::VectorXd qe = ToEigen(q);
  const Eigen::Vector3d tcp = cell_->kinematics->X_WT(qe).translation();
  int best = -1;
  double best_distance = 0;
  // A suction cup holds what its TCP touches; a gripper what lies between its open fingers.
  const std::vector<std::string> candidates =
      cell_->suction ? cell_->world->ObjectsAtPoint(tcp, options_.suction_tolerance)
                     : cell_->world->ObjectsInGraspZone(qe);
  for (const std::string& name : candidates) {
    for (std::size_t i = 0; i < object_names_.size(); ++i) {
      if (object_names_[i] != name || static_cast<int>(i) == layout.held) continue;
      const double distance = (cell_->world->BodyPose(name).translation() - tcp).norm();
      if (best < 0 || distance < best_distance) {
        best = static_cast<int>(i);
        best_distance = distance;
      }
    }
  }
  return best;
}

ObjectLayout KinematicCell::Grasp(const Joints& q, int object, const ObjectLayout& layout) {
  ObjectLayout next = layout;
  if (object < 0 || object >= static_cast<int>(object_names_.size())) return next;
  Apply(layout);
  const Eigen::Isometry3d X_WM = cell_->world->MountPose(ToEigen(q));
  Eigen::Isometry3d X_WO = FromPlacement(layout.poses[object]);
  if (cell_->suction) {
    // The vacuum draws the object onto the cup: its surface point nearest the TCP moves there.
    const Eigen::Vector3d p_WT = cell_->kinematics->X_WT(ToEigen(q)).translation();
    if (const auto nearest = cell_->world->NearestPointOn(object_names_[object], p_WT)) {
      X_WO.pretranslate(p_WT - *nearest);
    }
  }
  next.held = object;
  next.held_in_mount = ToPlacement(X_WM.inverse() * X_WO);
  // An object resting on a table touches it; lifting it off is not a collision.
  next.lifting_off = cell_->world->BodiesNear(object_names_[object], options_.contact_tolerance);
  return next;
}

ObjectLayout KinematicCell::Release(const Joints& q, const ObjectLayout& layout) {
  ObjectLayout next = layout;
  if (layout.held < 0) return next;
  const Eigen::Isometry3d X_WM = cell_->world->MountPose(ToEigen(q));
  next.poses[layout.held] = ToPlacement(X_WM * FromPlacement(layout.held_in_mount));
  next.held = -1;
  next.held_in_mount = Placement{};
  next.lifting_off.clear();
  return next;
}

std::uint64_t KinematicCell::LayoutHash(const ObjectLayout& layout) const {
  verification::ContentHash hash;
  hash.Add(cell_->robot_name).Add(cell_->tool_name);
  auto add = [&](const Placement& p) {
    for (double v : p.position) hash.Add(v);
    for (double v : p.rotation) hash.Add(v);
  };
  for (std::size_t i = 0; i < object_names_.size() && i < layout.poses.size(); ++i) {
    hash.Add(object_names_[i]);
    if (static_cast<int>(i) != layout.held) add(layout.poses[i]);  // a held object moves along
  }
  hash.Add(layout.held >= 0 ? std::string_view(object_names_[layout.held]) : std::string_view());
  if (layout.held >= 0) add(layout.held_in_mount);
  for (const std::string& body : layout.lifting_off) hash.Add(body);
  return hash.value();
}

void KinematicCell::Apply(const ObjectLayout& layout) {
  if (layout == applied_) return;
  auto& world = *cell_->world;
  if (layout.held != applied_.held || layout.held_in_mount != applied_.held_in_mount) {
    world.Attach(layout.held >= 0 ? object_names_[layout.held] : std::string(),
                 FromPlacement(layout.held_in_mount));
  }
  for (std::size_t i = 0; i < object_names_.size() && i < layout.poses.size(); ++i) {
    if (static_cast<int>(i) == layout.held) continue;
    if (i < applied_.poses.size() && layout.poses[i] == applied_.poses[i] &&
        static_cast<int>(i) != applied_.held) {
      continue;
    }
    // An object back where the workcell put it is placed with the workcell's bits, as the
    // world was built: what the world holds is a function of `layout` alone, whatever was
    // applied before (the caches and the workers, which start as built, rely on it).
    const Placement initial = ToPlacement(cell_->objects[i].second);
    world.SetObjectPose(object_names_[i], layout.poses[i] == initial
                                              ? cell_->objects[i].second
                                              : FromPlacement(layout.poses[i]));
  }
  std::set<std::pair<std::string, std::string>> ignored;
  if (layout.held >= 0) {
    for (const std::string& body : layout.lifting_off) {
      ignored.insert({object_names_[layout.held], body});
    }
  }
  world.SetIgnoredContacts(std::move(ignored));
  applied_ = layout;
}

MotionResult KinematicCell::Finish(const Joints& q0, MotionResult result) const {
  if (result.q_end.empty()) result.q_end = q0;
  const auto& kin = *cell_->kinematics;
  const auto& robot = kin.robot();
  for (std::size_t j = 0; j < q0.size() && j < result.q_end.size(); ++j) {
    const double velocity = robot.joints[robot.dof_joints[j]].velocity;
    if (velocity > 0) {
      result.joint_time = std::max(result.joint_time, std::abs(result.q_end[j] - q0[j]) / velocity);
    }
  }
  Eigen::Vector3d last = kin.X_WT(ToEigen(q0)).translation();
  for (const Joints& q : result.path) {
    const Eigen::Vector3d p = kin.X_WT(ToEigen(q)).translation();
    result.tcp_length += (p - last).norm();
    last = p;
  }
  return result;
}

const MotionResult* KinematicCell::CheckedMotion(const std::vector<std::uint64_t>& key,
                                                const ObjectLayout& layout) const {
  const auto found = motions_.find(key);
  if (found == motions_.end()) return nullptr;
  for (const auto& [checked_in, result] : found->second) {
    if (checked_in == layout) return &result;
  }
  return nullptr;
}

const MotionResult& KinematicCell::KeepMotion(std::vector<std::uint64_t> key,
                                              const ObjectLayout& layout, MotionResult result) {
  auto& kept = motions_[std::move(key)];
  kept.emplace_back(layout, std::move(result));
  return kept.back().second;
}

MotionResult KinematicCell::Ptp(const Joints& q0, const Joints& q1, const ObjectLayout& layout) {
  std::vector<std::uint64_t> key = BitsOf(q0);
  key.insert(key.begin(), 1);  // the kind
  for (const std::uint64_t bits : BitsOf(q1)) key.push_back(bits);
  if (const MotionResult* checked = CheckedMotion(key, layout)) return *checked;
  if (deferring_) {
    deferred_ptps_.push_back({q0, q1, layout});
    MotionResult guess;
    guess.q_end = q1;
    return Finish(q0, std::move(guess));
  }
  return KeepMotion(std::move(key), layout, PtpUnchecked(q0, q1, layout));
}

MotionResult KinematicCell::PtpUnchecked(const Joints& q0, const Joints& q1,
                                         const ObjectLayout& layout) {
  Apply(layout);
  verification::MotionOptions options;
  options.resolution = options_.resolution;
  options.checking = options_.motions;
  const MotionCheck check = verification::CheckPtp(*cell_->world, *cell_->kinematics, ToEigen(q0),
                                                   ToEigen(q1), options);
  MotionResult result = FromCheck(check);
  result.q_end = q1;
  return Finish(q0, std::move(result));
}

MotionResult KinematicCell::Lin(const Joints& q0, PoseId pose, const ObjectLayout& layout) {
  std::vector<std::uint64_t> key = BitsOf(q0);
  key.insert(key.begin(), 2);  // the kind
  key.push_back(static_cast<std::uint64_t>(IndexOf(pose)));
  if (const MotionResult* checked = CheckedMotion(key, layout)) return *checked;
  return KeepMotion(std::move(key), layout, LinUnchecked(q0, pose, layout));
}

MotionResult KinematicCell::LinUnchecked(const Joints& q0, PoseId pose,
                                         const ObjectLayout& layout) {
  Apply(layout);
  const auto& kin = *cell_->kinematics;
  const verification::TaughtPose& taught = cell_->poses.at(IndexOf(pose));
  const Eigen::Isometry3d target = taught.joints ? kin.X_WT(taught.q) : taught.X_WT;
  verification::MotionOptions options;
  options.resolution = options_.resolution;
  options.checking = options_.motions;
  const MotionCheck check = verification::CheckLin(*cell_->world, kin, ToEigen(q0), target, options);
  return Finish(q0, FromCheck(check));
}

MotionResult KinematicCell::Compliant(const Joints& q0, double translation, double rotation,
                                      int axis, const ObjectLayout& layout) {
  std::vector<std::uint64_t> key = BitsOf(q0);
  key.insert(key.begin(), 3);  // the kind
  key.push_back(std::bit_cast<std::uint64_t>(translation));
  key.push_back(std::bit_cast<std::uint64_t>(rotation));
  key.push_back(static_cast<std::uint64_t>(axis));
  if (const MotionResult* checked = CheckedMotion(key, layout)) return *checked;
  return KeepMotion(std::move(key), layout,
                    CompliantUnchecked(q0, translation, rotation, axis, layout));
}

MotionResult KinematicCell::CompliantUnchecked(const Joints& q0, double translation,
                                               double rotation, int axis,
                                               const ObjectLayout& layout) {
  Apply(layout);
  verification::MotionOptions options;
  options.resolution = options_.resolution;
  options.checking = options_.motions;
  const MotionCheck check = verification::CheckCompliant(*cell_->world, *cell_->kinematics,
                                                         ToEigen(q0), translation, rotation,
                                                         Eigen::Vector3d::Unit(std::clamp(axis, 0, 2)),
                                                         options);
  return Finish(q0, FromCheck(check));
}

std::optional<std::vector<Joints>> KinematicCell::DetourUncached(const Joints& q0,
                                                                 const Joints& q1,
                                                                 const ObjectLayout& layout) {
  Apply(layout);
  verification::PlanOptions plan;
  plan.max_iterations = options_.plan_iterations;
  plan.context = LayoutHash(layout);
  plan.checking = options_.motions;
  const auto detour = verification::PlanDetour(*cell_->world, *cell_->kinematics, ToEigen(q0),
                                               ToEigen(q1), plan);
  if (!detour) return std::nullopt;
  std::vector<Joints> via;
  for (std::size_t w = 1; w + 1 < detour->waypoints.size(); ++w) {
    via.push_back(FromEigen(detour->waypoints[w]));
  }
  return via;
}

ClearanceResult KinematicCell::Clearance(const Joints& q, const ObjectLayout& layout) {
  Apply(layout);
  const verification::StateCheck check = cell_->world->Check(ToEigen(q), true);
  ClearanceResult result;
  result.in_collision = check.in_collision;
  result.distance = check.in_collision ? 0 : check.clearance;
  result.body_a = check.in_collision ? check.body_a : check.closest_a;
  result.body_b = check.in_collision ? check.body_b : check.closest_b;
  return result;
}

std::vector<ClearanceSample> KinematicCell::ClearanceAlong(const std::vector<Joints>& path,
                                                          const ObjectLayout& layout,
                                                          std::size_t samples) {
  if (samples < 2 || path.empty()) {
    throw std::invalid_argument("KinematicCell::ClearanceAlong: needs a path and two samples");
  }
  // Cumulative joint-space arc length, so that samples are spread along the motion however
  // unevenly its states are.
  std::vector<double> length(path.size(), 0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    double d = 0;
    for (std::size_t j = 0; j < path[i].size() && j < path[i - 1].size(); ++j) {
      d += (path[i][j] - path[i - 1][j]) * (path[i][j] - path[i - 1][j]);
    }
    length[i] = length[i - 1] + std::sqrt(d);
  }
  const double total = length.back();
  std::vector<ClearanceSample> out;
  std::size_t segment = 1;
  for (std::size_t s = 0; s < samples; ++s) {
    const double fraction = static_cast<double>(s) / static_cast<double>(samples - 1);
    Joints q = path.front();
    if (path.size() > 1 && total > 0) {
      const double at = fraction * total;
      while (segment + 1 < path.size() && length[segment] < at) ++segment;
      const double span = length[segment] - length[segment - 1];
      const double t = span > 0 ? std::clamp((at - length[segment - 1]) / span, 0.0, 1.0) : 1.0;
      q = path[segment - 1];
      for (std::size_t j = 0; j < q.size() && j < path[segment].size(); ++j) {
        q[j] += t * (path[segment][j] - q[j]);
      }
    } else if (path.size() > 1 && fraction == 1) {
      q = path.back();
    }
    out.push_back({fraction, Clearance(q, layout)});
  }
  return out;
}

std::vector<BodyOutline> KinematicCell::Outlines(const Joints& q, const ObjectLayout& layout) const {
  std::vector<BodyOutline> out;
  if (!usable()) return out;
  const Eigen::VectorXd qe = ToEigen(q);
  const auto& robot = cell_->kinematics->robot();
  const std::vector<Eigen::Isometry3d> X_WL = cell_->kinematics->X_WL(qe);
  for (std::size_t l = 0; l < robot.links.size() && l < X_WL.size(); ++l) {
    for (const auto& shape : robot.links[l].shapes) {
      BodyOutline body{robot.links[l].name, BodyOutline::Kind::kRobotLink, {}};
      if (BoxCorners(shape, X_WL[l] * shape.X_LG, body.corners)) out.push_back(body);
    }
  }
  const Eigen::Isometry3d X_WM = cell_->world->MountPose(qe);
  if (cell_->tool) {
    const Eigen::VectorXd none = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(cell_->tool->dof()));
    const std::vector<Eigen::Isometry3d> X_ToolL = cell_->tool->LinkPoses(none);
    for (std::size_t l = 0; l < cell_->tool->links.size() && l < X_ToolL.size(); ++l) {
      for (const auto& shape : cell_->tool->links[l].shapes) {
        BodyOutline body{cell_->tool->links[l].name, BodyOutline::Kind::kToolLink, {}};
        if (BoxCorners(shape, X_WM * cell_->X_MTool * X_ToolL[l] * shape.X_LG, body.corners)) {
          out.push_back(body);
        }
      }
    }
  }
  const WorkcellValue& workcell = cell_->workcell;
  for (std::size_t b = 0; b < workcell.bodies.size() && b < cell_->shapes.size(); ++b) {
    const WorkcellBody& item = workcell.bodies[b];
    const std::optional<verification::CollisionShape>& shape = cell_->shapes[b];
    if (!shape || shape->kind == verification::CollisionShape::Kind::kMesh) continue;
    BodyOutline body{item.name.name, BodyOutline::Kind::kObstacle, {}};
    Eigen::Isometry3d X_WO = cell_->world->BodyPose(body.name);
    if (item.movable) {
      body.kind = BodyOutline::Kind::kObject;
      for (std::size_t i = 0; i < object_names_.size(); ++i) {
        if (object_names_[i] != body.name) continue;
        if (static_cast<int>(i) == layout.held) {
          body.kind = BodyOutline::Kind::kHeldObject;
          X_WO = X_WM * FromPlacement(layout.held_in_mount);
        } else if (i < layout.poses.size()) {
          X_WO = FromPlacement(layout.poses[i]);
        }
      }
    }
    if (BoxCorners(*shape, X_WO, body.corners)) out.push_back(body);
  }
  return out;
}

void KinematicCell::ExplainSelfCollision(const std::string& a, const std::string& b,
                                         Diagnostic& d) {
  if (!usable()) return;
  if (!sampler_) {
    sampler_ = std::make_unique<verification::SelfCollisionSampler>(
        *cell_->robot, cell_->tool ? &*cell_->tool : nullptr, cell_->mount_link, cell_->X_MTool,
        static_cast<unsigned>(jobs_));
  }
  double rate = 0;
  try {
    rate = sampler_->PairCollisionRate(a, b);
  } catch (const std::invalid_argument&) {
    return;  // not two links (a held object): nothing to say about the robot's geometry
  }
  if (rate <= 0.5) return;
  char buffer[200];
  std::snprintf(buffer, sizeof buffer,
                "`%s` and `%s` collide in %.0f %% of random configurations: overlapping geometry?",
                a.c_str(), b.c_str(), 100 * rate);
  d.notes.push_back({buffer, Span{}});
  if (!d.help) {
    d.help = "disable the pair with an SRDF (`srdf \"…\"` on the robot line) or `allow " + a +
             " with " + b + ";` in the workcell";
  }
}

std::string KinematicCell::Degrees(const Joints& q) {
  std::string out = "(";
  char buffer[32];
  for (std::size_t j = 0; j < q.size(); ++j) {
    std::snprintf(buffer, sizeof buffer, "%s%.1f", j ? ", " : "", q[j] * 180 / M_PI);
    out += buffer;
  }
  return out + ") deg";
}

}  // namespace lr
