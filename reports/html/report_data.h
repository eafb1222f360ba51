#pragma once
/// What the HTML report shows, gathered by GatherReport (pipeline/report.h) from the
/// check, analyze, verify and simulate phases. Plain data: strings, numbers and indices, so that
/// the renderer (html_report.h) is a pure function of it and tests can build one by hand.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lr::html {

/// One source line of an excerpt, split around the highlighted span.
struct ExcerptLine {
  std::uint32_t number = 0;  // 1-based
  std::string before, marked, after;
};

struct FindingNote {
  std::string message;
  std::string location;  // "path:line:col", empty when the note has no place
};

struct Finding {
  std::string code;      // "LR404"
  std::string severity;  // "error", "warning", "note"
  std::string message;
  std::string location;  // "path:line:col", empty for a finding without a place
  std::vector<ExcerptLine> excerpt;
  std::vector<FindingNote> notes;
  std::string help;
  std::vector<std::string> witness;  // `node:outcome` steps from `start`
  int net = -1;   // the net diagram that shows it (index into ReportData::nets), or -1
  int node = -1;  // the node in that diagram, or -1
};

/// A node of a net diagram: a node instance, the `start` pseudo-node or an outcome.
struct NetNode {
  enum class Kind { kStart, kNode, kOutcome };
  Kind kind = Kind::kNode;
  std::string name;           // instance or outcome name
  std::string model;          // the node's model (simple name), empty for start and outcomes
  std::string model_kind;     // "action", "skill", "task", "process"
  int target_net = -1;        // the diagram of the node's model, for drill-down, or -1
  int target_action = -1;     // the action panel of the node's model (ReportData::actions), or -1
  std::string worst;          // the worst severity of the findings on it, empty for none
  bool unreachable = false;   // LR403
  std::vector<int> findings;  // indices into ReportData::findings
};

struct NetEdge {
  int from = 0, to = 0;  // node indices
  std::string label;     // the source outcome, empty for `start` and outcome-less transitions
  bool dead = false;     // LR402
  std::string worst;     // the worst severity of the findings in its assignments, or empty
};

struct NetGraph {
  std::string name;            // "ScrewAssembly"
  std::string qualified_name;  // "assembly.screwing.ScrewAssembly"
  std::string kind;            // "skill", "task", "process"
  std::string file;            // its model file
  bool requested = true;       // false: shown because a requested net uses it
  std::vector<NetNode> nodes;
  std::vector<NetEdge> edges;
};

/// The bottom of the drill-down: an action a drawn net uses, with its source.
struct ActionInfo {
  std::string name, qualified_name, file;
  std::string source;                                      // the model file's text
  std::vector<std::pair<std::string, std::string>> exits;  // outcome, likelihood as written
  std::vector<int> findings;  // indices into ReportData::findings in the action's file
};

struct PoseRow {
  std::string pose, verdict, joints;       // joints in degrees, as `verify` prints them
  std::optional<double> clearance;         // m
  std::string closest;                     // "a – b"
  std::optional<double> worst_margin_deg;  // to the nearest joint limit
};

struct ClearancePoint {
  double fraction = 0;  // along the path, 0..1
  double distance = 0;  // m, 0 in collision
  bool collision = false;
};

struct MotionRow {
  std::string where, from, to, kind, verdict, held;
  double duration = 0;                  // s
  std::optional<double> min_clearance;  // m, from the profile
  std::vector<ClearancePoint> profile;  // empty when the motion could not be sampled
  std::string profile_source;           // how the profile was obtained, or why there is none
  std::string closest;                  // the bodies at `min_clearance`, "a – b"
};

struct NetProbability {
  std::string net;  // qualified name
  bool solved = false;
  std::string error;
  std::vector<std::pair<std::string, double>> outcomes;
  double stuck = 0, livelock = 0;
  std::optional<double> expected_time;  // s; nullopt when unbounded (livelock)
  double success_probability = 0;
  std::vector<std::string> success;
};

/// A workcell body at one step, as the 8 corners of its oriented box (m, world frame).
struct Body {
  std::string name;
  std::string kind;  // "robot", "tool", "obstacle", "object", "held"
  std::array<std::array<double, 3>, 8> corners{};
};

struct TraceStep {
  double time = 0, duration = 0;   // s
  std::vector<std::string> chain;  // instance names from the root to the action
  /// The diagram node of each level of `chain` below the root: (net index, node index), -1 when
  /// the level has no diagram.
  std::vector<std::pair<int, int>> active;
  std::string action, call, kind, outcome, held, note;
  bool joints_known = true;
  std::vector<double> joints_deg;
  std::array<double, 3> tcp_position{};  // m
  std::array<double, 3> tcp_rpy_deg{};   // roll, pitch, yaw
  std::optional<double> clearance;       // m at the end of the step
  std::vector<Body> bodies;              // robot, tool and objects at the end of the step
};

struct Trace {
  std::string root;  // the simulated model
  std::string mode;  // "first outcome" or "scenario FILE"
  std::vector<std::string> joint_names;
  std::vector<Body> fixed;  // obstacles, drawn once
  std::vector<TraceStep> steps;
  std::string end;  // how the run ended
};

struct ReportData {
  std::string title;
  std::string version;                                      // the tool's
  std::vector<std::pair<std::string, std::string>> config;  // what the run used, in order
  std::vector<std::string> inputs;                          // the model paths given
  std::size_t files_checked = 0;
  std::string timestamp;          // empty unless asked for (deterministic output otherwise)
  std::vector<Finding> findings;  // sorted as every renderer sorts them
  bool gate_passed = true;        // no errors (and no warnings with --werror)
  std::string gate_rule;          // "errors fail" or "errors and warnings fail"
  std::vector<NetGraph> nets;
  std::vector<ActionInfo> actions;
  std::string workcell;          // path, empty without `--workcell`
  double min_clearance = 0.010;  // m, the configured LR607 minimum (a line in the plots)
  std::vector<std::string> compliant_contacts;  // the workcell's `contact` pairs, "a with b"
  std::vector<PoseRow> poses;
  std::vector<MotionRow> motions;
  std::vector<NetProbability> probabilities;
  std::vector<Trace> traces;
};

}  // namespace lr::html
