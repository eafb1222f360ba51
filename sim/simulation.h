#pragma once
/// The kinematic simulation (docs/simulation.md): runs the statechart of a process,
/// task or skill in a workcell. Parameters are evaluated on every transition, actions act by the
/// stereotype of their robot API method, exits the robot state decides are decided, and the rest
/// are branches: explored all (exhaustive), or taken as a scenario file says. Every motion on an
/// explored path is checked in the workcell; findings carry the path that leads to them.

#include <cstdint>
#include <map>
#include <set>
#include <optional>
#include <string>
#include <vector>

#include "analysis/program.h"
#include "analysis/statechart.h"
#include "frontend/diagnostic.h"
#include "sim/program_cell.h"
#include "sim/scenario.h"
#include "verification/kinematic_cell.h"
#include "verification/verify.h"

namespace lr {

struct SimOptions {
  enum class Mode {
    kExhaustive,  // every branch, every cycle at most `max_cycles` times, identical states merged
    kScenario,    // the outcomes `scenario` names; elsewhere the one the state decides
    kFirst,       // at every branch the first possible outcome in source order
  };
  Mode mode = Mode::kExhaustive;
  int max_cycles = 2;  // K: how often one transition may be taken in one run of its net
  const Scenario* scenario = nullptr;
  bool trace = false;         // record a step list (scenario and first modes)
  bool record_paths = false;  // exhaustive: list every explored path (no merging; small nets)
  std::size_t max_states = 2'000'000;  // exploration stops here with a note
};

/// One executed action.
struct TraceStep {
  double time = 0;                 // s at the end of the step
  std::vector<std::string> chain;  // instance names from the root to the action
  std::string action;              // the action model
  std::string call;                // the robot API call, `arm.moveTo`
  std::string kind;                // ptp, lin, compliant, grasp, release, sensor, opaque
  std::string outcome;
  double duration = 0;             // s
  bool joints_known = true;
  Joints q;
  Placement tcp;
  std::string held;                // the object attached to the tool after the step
  std::optional<ClearanceResult> clearance;  // at the end of the step
  std::string note;                // "stopped by contact of …", "target not known", …
};

/// How one explored path ends.
struct PathEnd {
  enum class Kind { kOutcome, kCut, kStopped, kStuck };
  Kind kind = Kind::kOutcome;
  std::string outcome;  // kOutcome: the root's outcome
};

struct ExploredPath {
  std::vector<std::string> steps;  // `first/pick/grasp:grasped`
  PathEnd end;
  double time = 0;
};

struct SimulationReport {
  std::string root;                 // the simulated model
  std::size_t states = 0;           // distinct states explored
  std::size_t steps = 0;            // actions executed (merged states count once)
  std::uint64_t paths = 0;          // complete paths (saturates)
  std::uint64_t cut_paths = 0;      // paths cut by the cycle limit
  std::uint64_t stopped_paths = 0;  // paths the run-time system would stop (LR612, LR613, …)
  std::size_t motions_checked = 0;  // distinct motions checked in the workcell
  double motion_seconds = 0;        // wall time spent checking them
  std::size_t motions_unknown = 0;  // motion executions not checked (target or start not known)
  std::size_t targets_unknown = 0;  // of them: the target's value was not known (LR616)
  /// Of them: the target pose is unreachable or in collision, or an earlier such motion left
  /// the start unknown (LR618), with those target poses.
  std::size_t motions_blocked = 0;
  std::set<std::string> blocking_poses;
  bool complete = true;             // false when `max_states` stopped the exploration
  std::optional<double> min_cycle, max_cycle;  // s over complete paths
  std::vector<std::string> outcomes;  // root outcomes reached, in declaration order
  std::vector<MotionRow> motions;
  /// Per action instance (path below the root): total duration and number of distinct states
  /// that ran it, for the mean durations of the probabilistic analysis.
  std::map<std::string, std::pair<double, std::uint64_t>> action_durations;
  std::vector<TraceStep> trace;       // scenario and first modes with `trace`
  PathEnd end;                        // scenario and first modes
  std::vector<ExploredPath> explored;  // `record_paths`
};

/// Simulates `root` (a process, task or skill) in `cell`, starting at `home` (LR611 without it).
/// Findings go to `sink`.
SimulationReport Simulate(const Program& program, const ModelSymbol& root, KinematicCell& cell,
                          DiagnosticSink& sink, const SimOptions& options);

/// The models among the requested ones that no other requested model uses as a node: what
/// `lightrocks verify` simulates.
std::vector<const ModelSymbol*> SimulationRoots(const Program& program,
                                                const std::vector<bool>& requested);

}  // namespace lr
