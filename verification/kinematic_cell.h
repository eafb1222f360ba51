#pragma once
/// A workcell built into a robot, a tool and a collision world, seen through plain types: joint
/// vectors and placements instead of Eigen, names instead of FCL objects. The simulation
/// (sim/) drives it; `Verify` (verify.h) checks taught poses in it. docs/verification.md gives
/// the semantics of every query. It is built from the workcell's resolved value
/// (frontend/workcell_value.h) and keeps its taught poses by the value's `PoseId`s, the SRDF
/// group states after them. No Eigen, FCL or OMPL in this header.

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/symbol_table.h"
#include "frontend/workcell_value.h"
#include "verification/verify_options.h"

namespace lr {

namespace verification {
struct Cell;
class SelfCollisionSampler;
}

/// Joint values in SI units (rad, m), in the order of the robot's moving joints.
using Joints = std::vector<double>;

/// A rigid placement: position in metres and unit quaternion (w, x, y, z).
struct Placement {
  std::array<double, 3> position{0, 0, 0};
  std::array<double, 4> rotation{1, 0, 0, 0};
  friend bool operator==(const Placement&, const Placement&) = default;
};

/// Where every movable object of the workcell is, and which one the tool holds.
struct ObjectLayout {
  std::vector<Placement> poses;  // per object (object_names order), in the world
  int held = -1;                 // index of the held object, -1 when the tool holds nothing
  Placement held_in_mount;       // the held object in the mount link's frame
  /// Bodies the held object rested on when it was grasped: it may touch them until the first
  /// motion after the grasp has lifted it off.
  std::vector<std::string> lifting_off;
  friend bool operator==(const ObjectLayout&, const ObjectLayout&) = default;
};

struct MotionResult {
  enum class Verdict { kFree, kCollides, kSingular, kLeavesWorkspace };
  Verdict verdict = Verdict::kFree;
  double fraction = 0;         // where along the path the problem is, 0..1
  std::string body_a, body_b;  // kCollides
  std::string detail;          // kSingular, kLeavesWorkspace
  std::size_t samples = 0;     // states checked
  Joints q_end;                // where the motion ends (a compliant one possibly early)
  bool stopped = false;        // a compliant motion ended before its full displacement
  std::string stop_reason;
  double tcp_length = 0;       // m travelled by the TCP along the checked path
  double joint_time = 0;       // s: the slowest joint at its velocity limit
  std::vector<Joints> path;    // the checked states, start to end
};

/// How close the robot, tool and held object come to everything else at one configuration.
struct ClearanceResult {
  bool in_collision = false;
  double distance = 0;  // m, smallest distance between bodies that must stay apart
  std::string body_a, body_b;
};

/// The clearance at one point along a joint path (for clearance-along-the-path plots).
struct ClearanceSample {
  double fraction = 0;  // 0 at the start, 1 at the end, by joint-space arc length
  ClearanceResult clearance;
};

/// A body of the workcell at one configuration, as the 8 corners of its oriented bounding box in
/// the world (m): enough for top and side projections in reports.
struct BodyOutline {
  enum class Kind { kRobotLink, kToolLink, kObstacle, kObject, kHeldObject };
  std::string name;
  Kind kind = Kind::kObstacle;
  std::array<std::array<double, 3>, 8> corners{};
};

class KinematicCell {
 public:
  /// Reads the robot and tool the resolved `workcell` names (its files relative to its path) and
  /// builds the world; problems are LR610 findings, a Cartesian `home` without IK solution
  /// LR601. `usable()` is false when the robot could not be read. The cell keeps a copy of
  /// `workcell`.
  static std::unique_ptr<KinematicCell> Build(const WorkcellValue& workcell,
                                              SourceManager& sources, DiagnosticSink& sink,
                                              const VerifyOptions& options);
  ~KinematicCell();
  KinematicCell(const KinematicCell&) = delete;
  KinematicCell& operator=(const KinematicCell&) = delete;

  bool usable() const;
  /// What the cell was built from.
  const WorkcellValue& workcell() const;
  const VerifyOptions& options() const { return options_; }
  std::size_t dof() const;
  std::vector<std::string> joint_names() const;
  /// The `home` joint pose (a Cartesian `home` solved by IK), or nullopt when the workcell has
  /// none or it cannot be used (`PoseFailed("home")`).
  std::optional<Joints> home() const;

  /// The device an interface is bound to (`bind Arm -> lbr;`), empty when unbound.
  std::string DeviceOf(const InterfaceSymbol& interface) const;
  const std::string& robot_name() const;
  const std::string& tool_name() const;

  /// The taught pose (of the workcell, or an SRDF group state) of that name, usable or not.
  std::optional<PoseId> FindPose(std::string_view name) const;
  const std::string& PoseName(PoseId pose) const;
  /// True for a taught pose whose values can be used (a motion can go there).
  bool HasPose(PoseId pose) const;
  bool HasPose(std::string_view name) const;
  /// True for a pose the workcell teaches that cannot be used; its finding is at the workcell
  /// (LR610: joint count, a value that is no finite number; LR601: a Cartesian `home` without IK
  /// solution). Motions to it are not checked.
  bool PoseFailed(PoseId pose) const;
  bool PoseFailed(std::string_view name) const;
  /// The `pose` item in the workcell (or the SRDF `<group_state>`), for notes.
  Span PoseSpan(PoseId pose) const;
  Span PoseSpan(std::string_view name) const;
  struct PoseSolution {
    bool reachable = false;
    bool collision_free = false;
    Joints q;
    std::string why;  // when not reachable
  };
  /// The configuration for a taught pose coming from `q_from` (IK for a Cartesian pose from
  /// `q_from`, or from its `near` joints, preferring collision-free solutions in `layout`).
  /// Solved once per pose, start and layout: a second call with the same three (bit for bit)
  /// returns the first answer (`solve_stats()`). @pre `HasPose(pose)`.
  PoseSolution Solve(PoseId pose, const Joints& q_from, const ObjectLayout& layout);
  /// By name, for callers that hold one (an editor's hover): "the workcell teaches no pose" for
  /// a name that is no usable pose.
  PoseSolution Solve(std::string_view pose, const Joints& q_from, const ObjectLayout& layout);
  /// How often `Solve` ran the IK (or, for a joint pose, the collision check) and how often it
  /// answered from what it had solved before.
  struct SolveStats {
    std::size_t solved = 0;
    std::size_t reused = 0;
  };
  const SolveStats& solve_stats() const { return solve_stats_; }
  /// A joint within the configured margin of a limit (LR608).
  struct TightJoint {
    std::string joint;
    double margin = 0;  // rad or m to the nearer limit
    double limit = 0;   // that limit
  };
  /// The joints of `q` within `options().joint_limit_margin` of a limit (unbounded joints never).
  std::vector<TightJoint> TightJoints(const Joints& q) const;
  /// The TCP in the world.
  Placement Tcp(const Joints& q) const;
  /// True when the TCP at `q` is at the taught pose (0.1 mm, 0.01°). @pre `HasPose(pose)`.
  bool AtPose(const Joints& q, PoseId pose) const;

  const std::vector<std::string>& object_names() const { return object_names_; }
  ObjectLayout InitialLayout() const;
  /// The movable object between the open fingers at `q` (the one nearest the TCP), or -1.
  int ObjectInGraspZone(const Joints& q, const ObjectLayout& layout);
  bool has_grasp_zone() const;
  /// True for a vacuum gripper (`tool … suction;`).
  bool suction() const;
  /// `layout` after the tool at `q` closes on `object`: held, in the mount frame, lifting off
  /// what it rests on.
  ObjectLayout Grasp(const Joints& q, int object, const ObjectLayout& layout);
  /// `layout` after the tool at `q` opens: the held object stays where it is.
  ObjectLayout Release(const Joints& q, const ObjectLayout& layout);

  /// Motions as docs/verification.md "What is checked" defines them, in `layout`.
  MotionResult Ptp(const Joints& q0, const Joints& q1, const ObjectLayout& layout);
  /// @pre `HasPose(pose)`.
  MotionResult Lin(const Joints& q0, PoseId pose, const ObjectLayout& layout);
  /// `axis` 0, 1, 2: the TCP's x, y or z axis.
  MotionResult Compliant(const Joints& q0, double translation, double rotation, int axis,
                         const ObjectLayout& layout);
  /// A collision-free joint path from `q0` to `q1` (OMPL), as via points without the ends;
  /// nullopt when none is found in `options().plan_iterations` iterations. Seeded from `q0`,
  /// `q1` and `layout`: the same query gives the same path whatever was asked before it.
  std::optional<std::vector<Joints>> Detour(const Joints& q0, const Joints& q1,
                                            const ObjectLayout& layout);
  ClearanceResult Clearance(const Joints& q, const ObjectLayout& layout);
  /// The clearance at `samples` points evenly spaced by joint-space arc length along the
  /// piecewise-linear joint path through `path` (a PTP is `{q0, q1}`, a LIN the `path` of its
  /// MotionResult), both ends included. @pre `samples >= 2`, `path` not empty.
  std::vector<ClearanceSample> ClearanceAlong(const std::vector<Joints>& path,
                                              const ObjectLayout& layout, std::size_t samples = 24);
  /// Every collision body of the robot, the tool, the fixed obstacles and the movable objects at
  /// configuration `q` in `layout`, in that order (meshes are left out: their extent is not known
  /// without reading the file again).
  std::vector<BodyOutline> Outlines(const Joints& q, const ObjectLayout& layout) const;

  /// For a self-collision between links `a` and `b` at one configuration: when that pair
  /// collides in more than half of seeded random configurations, a note saying how often (the
  /// geometry overlaps; the pair is one to filter) and a help to filter it.
  void ExplainSelfCollision(const std::string& a, const std::string& b, Diagnostic& d);

  /// "(0.0, 30.0, …) deg"
  static std::string Degrees(const Joints& q);

  /// The threads independent checks are spread over: `options().jobs`, 0 made every core.
  std::size_t jobs() const { return jobs_; }
  /// A taught pose to solve ahead of `Solve`.
  struct SolveQuery {
    PoseId pose;
    Joints from;
    ObjectLayout layout;
  };
  /// Solves `queries` ahead, spread over `jobs()` threads (each on its own copy of the
  /// collision world); `Solve` then answers them with the same bits, and counts them in
  /// `solve_stats()` as if it had solved them itself. Queries `Solve` has answered are skipped.
  /// @pre `HasPose(query.pose)` for every query.
  void PrefetchSolutions(const std::vector<SolveQuery>& queries);
  /// Runs `task(cell, i)` for every `i < count`, spread over `jobs()` threads, each with its own
  /// copy of the cell (robot, world, poses) holding `layout`; with one job, on this cell. A task
  /// writes its result into its own slot `i`: which thread runs which `i` varies from run to run.
  void ForEach(std::size_t count, const ObjectLayout& layout,
               const std::function<void(verification::Cell& cell, std::size_t i)>& task);
  /// While deferring, `Ptp` and `Detour` note each query they cannot answer from what was
  /// checked before and answer a guess: a PTP free of collisions, ending at `q1`, and no detour
  /// (for a run whose findings are thrown away: neither answer steers a path, the guess only
  /// leaves the verdict to the check). `RunDeferredChecks` then checks the noted motions, and
  /// searches a detour for those that collide and for the noted detours, spread over `jobs()`
  /// threads; later calls with the same query answer what was found (each check is a function
  /// of its query and layout alone).
  void DeferChecks(bool defer) { deferring_ = defer; }
  void RunDeferredChecks();

  /// For the other verification passes.
  verification::Cell& internal() { return *cell_; }

 private:
  KinematicCell() = default;
  void Apply(const ObjectLayout& layout);
  /// What the collision world holds in `layout`, hashed: the context of a detour's seed.
  std::uint64_t LayoutHash(const ObjectLayout& layout) const;
  MotionResult Finish(const Joints& q0, MotionResult result) const;
  PoseSolution SolveUncached(PoseId pose, const Joints& q_from, const ObjectLayout& layout);
  /// The answer of an earlier motion check with the same key (kind, start and target bits) in
  /// the same layout, or null.
  const MotionResult* CheckedMotion(const std::vector<std::uint64_t>& key,
                                    const ObjectLayout& layout) const;
  const MotionResult& KeepMotion(std::vector<std::uint64_t> key, const ObjectLayout& layout,
                                 MotionResult result);
  MotionResult PtpUnchecked(const Joints& q0, const Joints& q1, const ObjectLayout& layout);
  MotionResult LinUnchecked(const Joints& q0, PoseId pose, const ObjectLayout& layout);
  MotionResult CompliantUnchecked(const Joints& q0, double translation, double rotation, int axis,
                                  const ObjectLayout& layout);
  /// A Cartesian `home` solved once from zero joints (or its `near`), LR601 without solution.
  void SolveCartesianHome(DiagnosticSink& sink);
  /// Solve's key: the pose, and the start's bits when the answer depends on it.
  std::pair<PoseId, std::vector<std::uint64_t>> SolutionKey(PoseId pose, const Joints& q_from) const;
  /// A cell of its own for thread `w` of ForEach (w >= 1; thread 0 is this cell), made on first
  /// use: the same robot and kinematics, a clone of the world as it was built.
  KinematicCell& Worker(std::size_t w);
  std::optional<std::vector<Joints>> DetourUncached(const Joints& q0, const Joints& q1,
                                                    const ObjectLayout& layout);
  /// Runs `task(cell, i)` for every `i < count` on up to `jobs()` threads, thread 0 on this cell
  /// and thread w on Worker(w).
  void Spread(std::size_t count, const std::function<void(KinematicCell& cell, std::size_t i)>& task);

  std::unique_ptr<verification::Cell> cell_;
  std::unique_ptr<verification::SelfCollisionSampler> sampler_;  // made on first use
  VerifyOptions options_;
  std::vector<std::string> object_names_;
  ObjectLayout applied_;  // what the collision world currently holds
  std::size_t jobs_ = 1;
  std::vector<std::unique_ptr<KinematicCell>> workers_;  // [w - 1] is thread w's
  /// Solve's answers by pose and start (the start's bits; empty where it does not matter), then
  /// by layout; `prefetched` until Solve first answers it (PrefetchSolutions).
  struct KeptSolution {
    ObjectLayout layout;
    PoseSolution solution;
    bool prefetched = false;
  };
  std::map<std::pair<PoseId, std::vector<std::uint64_t>>, std::vector<KeptSolution>> solutions_;
  /// Queries noted while deferring (DeferChecks), and the detour answers by start and target
  /// bits, then by layout.
  bool deferring_ = false;
  struct MotionQuery {
    Joints q0, q1;
    ObjectLayout layout;
  };
  std::vector<MotionQuery> deferred_ptps_;
  std::vector<MotionQuery> deferred_detours_;
  std::map<std::vector<std::uint64_t>,
           std::vector<std::pair<ObjectLayout, std::optional<std::vector<Joints>>>>>
      detours_;
  SolveStats solve_stats_;
  /// Ptp, Lin and Compliant answers by key, then by layout: each is a function of its inputs
  /// and the layout alone, so that a replayed run (the report's) reuses the exhaustive
  /// simulation's checks.
  std::map<std::vector<std::uint64_t>, std::vector<std::pair<ObjectLayout, MotionResult>>>
      motions_;
};

}  // namespace lr
