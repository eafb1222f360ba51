#pragma once
// The simulation state and one step of it: executing the running action (with the meaning of
// its robot API method's stereotype) and following its outcome through the statechart to the
// next action. Exploration strategies (sim/simulate.cc) drive it.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "analysis/statechart.h"
#include "sim/internal/value.h"
#include "sim/simulation.h"
#include "verification/kinematic_cell.h"

namespace lr::sim {

/// One active state of the statechart: a net running one of its nodes, or the running action.
struct Frame {
  int state = 0;              // index into Statechart::states
  std::vector<Value> params;  // parallel to the model's ModelInfo::params
  /// Net frames: how often each of its transitions was taken in this run of the net.
  std::vector<std::pair<int, std::uint8_t>> taken;
};

struct Robot {
  bool known = true;        // false: the configuration is not known (a target was not)
  Joints q;
  bool closed = false;      // the gripper
  bool grip_known = true;   // false: closed where the configuration was not known
  ObjectLayout objects;
  std::string at;           // the taught pose the robot is at, for messages ("" when none)
};

struct State {
  std::vector<Frame> stack;  // the root's frame first, the running action's frame last
  Robot robot;
};

/// Appends an exact, deterministic encoding of the state (for merging identical states).
void Encode(const State& state, std::string& out);

/// What executing the running action did.
struct Execution {
  Robot robot;                        // after the call
  double duration = 0;                // s
  std::string call, kind, note;
  std::vector<std::string> outcomes;  // possible outcomes in source order
  bool stopped = false;               // the run-time system would stop here (LR612, LR613)
};

/// Where following an outcome leads: the next state, or the end of the path.
struct Advance {
  std::optional<State> next;
  PathEnd end;
};

class Machine {
 public:
  Machine(const Program& program, const ModelSymbol& root, KinematicCell& cell,
          DiagnosticSink& sink, const SimOptions& options, SimulationReport& report);

  /// The state before the first action, or nullopt (the path ends at once in `end`).
  std::optional<State> Start(PathEnd& end);
  /// Runs the running action of `state`. Findings carry `witness` plus this action. The call's
  /// arguments are its expressions evaluated, or `arguments` when a caller (generated code on
  /// the simulation) made the call with values of its own.
  Execution Execute(const State& state, const std::vector<WitnessStep>& witness,
                    const std::vector<Value>* arguments = nullptr);
  /// Leaves the running action with `outcome`, robot state `robot`.
  Advance Follow(const State& state, Robot robot, const std::string& outcome);

  /// Instance names from the root (excluded) to the running action: `first/pick/grasp`.
  std::string PathOf(const State& state) const;
  std::vector<std::string> ChainOf(const State& state) const;
  Span SpanOf(const State& state) const;
  const Statechart& chart() const { return chart_; }
  /// What the robot state decides of a `<<sensor>>` call; unknown for the rest.
  Value Sensor(const Robot& robot, const CallSite& call, const Value& receiver,
               const std::vector<Value>& args) const;

 private:
  Advance Propagate(State next, int child, std::string outcome);
  std::optional<std::string> Enter(State& state, int target,
                                   const std::vector<StatechartBinding>& bindings,
                                   const ModelInfo* parent_info,
                                   const std::vector<Value>* parent_params);
  std::vector<Value> Bind(const ModelInfo& target, const std::vector<StatechartBinding>& bindings,
                          const ModelInfo* parent_info, const std::vector<Value>* parent_params);
  void Move(const State& state, const std::string& kind, const CallSite& call,
            const std::vector<Value>& args, const std::vector<WitnessStep>& witness,
            Execution& execution);
  /// A motion the simulation could not check (a row in the motion table, once per place,
  /// start, target, held object and reason).
  void Unchecked(const State& state, MotionKind kind, const std::string& to,
                 const std::string& held, UncheckedReason why);
  void ReportMotion(const State& state, const std::string& kind, PoseId to, Span at,
                    const MotionResult& result, const Joints& q_target,
                    const ObjectLayout& layout, const std::vector<WitnessStep>& witness);
  /// LR608 at the configuration a motion to `target` ends in, for the joints near a limit there
  /// that the pose table's configuration (solved from `home`) keeps clear.
  void CheckJointMargins(const State& state, PoseId target, const Joints& q, Span at,
                         const std::vector<WitnessStep>& witness);
  Diagnostic* Report(Code code, Span span, const std::string& message,
                     const std::vector<WitnessStep>& witness, const State& state);
  std::string FromName(const Robot& robot) const;

  const Program& program_;
  const ModelSymbol& root_;
  KinematicCell& cell_;
  DiagnosticSink& sink_;
  const SimOptions& options_;
  SimulationReport& report_;
  Statechart chart_;
  std::map<std::pair<int, std::string>, int> transition_of_;  // (source state, outcome) → index
  std::set<std::string> reported_;                            // findings already given
  std::set<std::string> unchecked_;                           // rows of unchecked motions
  std::map<std::string, MotionResult> motions_;               // checked motions by key
  Joints start_q_;
};

}  // namespace lr::sim
