#pragma once
// Checking motions for collisions without gaps, and planning detours with OMPL.

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "verification/internal/collision_world.h"
#include "verification/internal/kinematics.h"
#include "verification/verify_options.h"

namespace lr::verification {

struct MotionCheck {
  enum class Verdict { kFree, kCollides, kSingular, kLeavesWorkspace };
  Verdict verdict = Verdict::kFree;
  double fraction = 0;        // where along the path the problem is (0..1)
  std::string body_a, body_b;  // kCollides
  std::string detail;          // kSingular, kLeavesWorkspace
  std::size_t samples = 0;     // states checked
  Eigen::VectorXd q_end;       // the configuration reached (LIN: from IK along the line)
  std::vector<Eigen::VectorXd> path;  // the checked states (for clearance plots and replay)
  bool stopped = false;        // a compliant motion ended before its full displacement
  std::string stop_reason;     // "contact of `screw` with `fixture`", "joint limits"
};

struct MotionOptions {
  double resolution = 0.002;  // m: no point of the robot moves more between two checks
  /// kCertified: conservative advancement (internal/certified_motion.h) instead of samples;
  /// `resolution` then only spaces a LIN's or compliant motion's steps along the line.
  MotionChecking checking = MotionChecking::kSampled;
  bool allow_contacts = false;
  double min_singular_value = 1e-3;
};

/// Joint-space straight line from `q0` to `q1`, sampled so that no point of the robot, tool or
/// attached object moves more than `resolution` between checks (a bound from SweepRadii), or
/// certified. `samples` counts the configurations checked (certified: those where distances
/// were measured); `path` holds the resolution's samples either way, up to a collision.
MotionCheck CheckPtp(const CollisionWorld& world, const Kinematics& kinematics,
                     const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                     const MotionOptions& options = {});

/// Cartesian straight line of the TCP (position linear, orientation slerp) from FK(q0) to
/// `X_WT_target`, followed with IK at each step.
MotionCheck CheckLin(const CollisionWorld& world, const Kinematics& kinematics,
                     const Eigen::VectorXd& q0, const Eigen::Isometry3d& X_WT_target,
                     const MotionOptions& options = {});

/// A compliant motion: the TCP moves `translation` along `axis` (in its own frame) while it
/// turns by `rotation` about that axis, followed with IK. A motion with a translation (a push) ends early,
/// in contact, at the last state before a pair the workcell allows to touch would touch; a pure
/// rotation turns on through allowed contacts. Any motion ends where no configuration within the
/// joint limits follows the path. A pair that touches without being allowed is a collision.
MotionCheck CheckCompliant(const CollisionWorld& world, const Kinematics& kinematics,
                           const Eigen::VectorXd& q0, double translation, double rotation,
                           const Eigen::Vector3d& axis, const MotionOptions& options = {});

/// The OMPL planner of a detour search: RRTConnect for `verify`; the others only for
/// lr_bench_verification's comparison.
enum class DetourPlanner { kRrtConnect, kBiTrrt, kLazyRrt };

struct PlanOptions {
  /// RRTConnect iterations at most (each samples one configuration, grows one tree towards it
  /// and the other tree towards the first). A count, never a time: a query gives the same
  /// answer on any machine under any load.
  std::size_t max_iterations = kDefaultPlanIterations;
  /// What the query depends on besides its two ends: what the tool holds and where the objects
  /// are (KinematicCell::Detour hashes its ObjectLayout). Mixed into the seed.
  std::uint64_t context = 0;
  /// How a motion between two states is judged: sampled (OMPL's discretisation) or certified.
  MotionChecking checking = MotionChecking::kSampled;
  DetourPlanner planner = DetourPlanner::kRrtConnect;
  /// Sampled motions only: judge each motion with OMPL's DiscreteMotionValidator, which checks
  /// every state of it, instead of skipping the states distances prove free. The same answers
  /// and detours, slower: lr_bench_verification's baseline.
  bool every_state = false;
};

/// A 64-bit FNV-1a hash over values, for seeds that come from what a query asks: the same
/// values give the same hash in every process, build and order of queries.
class ContentHash {
 public:
  ContentHash& Add(double value);  // by value: -0.0 and 0.0 hash alike
  ContentHash& Add(std::uint64_t value);
  ContentHash& Add(std::string_view text);  // with its length, so that "ab","c" ≠ "a","bc"
  ContentHash& Add(const Eigen::VectorXd& values);
  std::uint64_t value() const { return state_; }

 private:
  void AddBytes(const void* data, std::size_t size);
  std::uint64_t state_ = 14695981039346656037ull;
};

/// The seed of a detour query: a hash of the (clamped) ends, `context` and the kind of query.
/// The iteration bound is not part of it, so that a search with more iterations repeats the
/// shorter one first and finds every detour the shorter one finds.
std::uint64_t DetourSeed(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                         std::uint64_t context);

struct PlannedDetour {
  std::vector<Eigen::VectorXd> waypoints;  // q0, the via configurations, q1
  std::size_t iterations = 0;              // RRTConnect iterations until the trees connected
};

/// A collision-free joint-space path from `q0` to `q1` found with OMPL's RRTConnect and
/// shortened, nullopt when none is found within `options.max_iterations` or an end collides.
/// A motion between two states is valid as OMPL's DiscreteMotionValidator judges it (with the
/// states distances prove free skipped: SegmentSweep), or certified (`options.checking`).
/// Deterministic: every random number of the search comes from generators seeded with
/// DetourSeed(q0, q1, options.context), so that the answer depends only on the query (and the
/// world's state), not on earlier queries, the process or the machine's load.
std::optional<PlannedDetour> PlanDetour(const CollisionWorld& world, const Kinematics& kinematics,
                                        const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                                        const PlanOptions& options = {});

}  // namespace lr::verification
