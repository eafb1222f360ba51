// The simulation: scenario runs with exact traces, exhaustive path sets, the cycle bound,
// attach and detach in the collision world, run-time stops, and deterministic traces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "pipeline/check.h"
#include "pipeline/kinematic.h"
#include "sim/simulated_robot.h"
#include "sim/simulation.h"
#include "sim/trace.h"
#include "verification/verify.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
const std::string kSource = LR_SOURCE_DIR;

// Models of the shipped library and of tests/sim/models, in one workcell.
class Bench {
 public:
  explicit Bench(const std::string& workcell = "models/cells/ScrewCell.workcell") {
    run_ = RunCheck(CheckOptionsFor({kSource + "/models/assembly", kSource + "/models/lbr",
                                     kSource + "/models/domain", kSource + "/tests/sim/models",
                                     kSource + "/" + workcell},
                                    {kSource + "/models", kSource + "/tests/sim/models"}));
    for (std::size_t i = 0; i < run_->models.files.size(); ++i) {
      const ModelSymbol* model = run_->symbols->ModelOfFile(i);
      if (model != nullptr && model->kind == ast::ModelKind::kWorkcell &&
          fs::path(run_->models.files[i].display_path).filename() == fs::path(workcell).filename()) {
        cell_ = BuildKinematicCell(*run_->program, *model, run_->models.sources, sink, {});
      }
    }
  }
  bool ready() const { return cell_ != nullptr && cell_->usable(); }
  const Program& program() const { return *run_->program; }
  KinematicCell& cell() { return *cell_; }

  const ModelSymbol* Model(const std::string& name) const {
    for (const ModelSymbol& model : run_->symbols->models()) {
      if (model.name == name) return &model;
    }
    return nullptr;
  }
  SimulationReport Run(const std::string& model, SimOptions options) {
    return Simulate(*run_->program, *Model(model), *cell_, sink, options);
  }
  Scenario ScenarioOf(const std::string& text) {
    const FileId file = run_->models.sources.Add("test.scenario", text);
    return ParseScenario(run_->models.sources, file, sink);
  }
  std::vector<std::string> Codes() const {
    std::vector<std::string> codes;
    for (const Diagnostic& d : sink.diagnostics()) codes.emplace_back(Info(d.code).name);
    return codes;
  }

  DiagnosticSink sink;

 private:
  std::unique_ptr<CheckRun> run_;
  std::unique_ptr<KinematicCell> cell_;
};

std::vector<std::string> Steps(const SimulationReport& report) {
  std::vector<std::string> steps;
  for (const TraceStep& step : report.trace) {
    std::string path;
    for (std::size_t c = 1; c < step.chain.size(); ++c) path += (c > 1 ? "/" : "") + step.chain[c];
    steps.push_back(path + ":" + step.outcome + (step.held.empty() ? "" : " [" + step.held + "]"));
  }
  return steps;
}

TEST(Simulation, ScenarioRunGivesTheExactTrace) {
  Bench bench;
  ASSERT_TRUE(bench.ready());
  const Scenario scenario = bench.ScenarioOf(
      "# the first try misses the screw, the second screws it in at the first spin\n"
      "first/pick/grasp missed\n"
      "retry/pick/grasp grasped\n"
      "retry/place/seat inContact\n"
      "retry/screwing/spin tightened\n");
  SimOptions options;
  options.mode = SimOptions::Mode::kScenario;
  options.scenario = &scenario;
  options.trace = true;
  const SimulationReport report = bench.Run("ScrewAssembly", options);
  EXPECT_TRUE(bench.sink.diagnostics().empty()) << bench.Codes().front();
  const std::vector<std::string> expected = {
      "first/pick/open:opened",          "first/pick/approach:reached",
      "first/pick/descend:reached",      "first/pick/grasp:missed [screw]",
      "first/abort/release:opened",      "first/abort/lift:reached",
      "retry/pick/open:opened",          "retry/pick/approach:reached",
      "retry/pick/descend:reached",      "retry/pick/grasp:grasped [screw]",
      "retry/pick/lift:reached [screw]", "retry/place/approach:reached [screw]",
      "retry/place/descend:reached [screw]", "retry/place/seat:inContact [screw]",
      "retry/screwing/spin:tightened [screw]", "retry/retreat/release:opened",
      "retry/retreat/lift:reached"};
  EXPECT_EQ(Steps(report), expected);
  EXPECT_EQ(report.end.kind, PathEnd::Kind::kOutcome);
  EXPECT_EQ(report.end.outcome, "assembled");
  // Time only grows, and the motions took time at the joints' velocity limits.
  double last = 0;
  for (const TraceStep& step : report.trace) {
    EXPECT_GE(step.time, last);
    last = step.time;
    EXPECT_TRUE(step.joints_known);
    ASSERT_TRUE(step.clearance.has_value());
    EXPECT_FALSE(step.clearance->in_collision) << step.chain.back();
  }
  EXPECT_GT(last, 1.0);
  ASSERT_TRUE(report.min_cycle.has_value());
  EXPECT_DOUBLE_EQ(*report.min_cycle, last);
}

TEST(Simulation, ScenarioThatDoesNotFitIsLR614) {
  Bench bench;
  ASSERT_TRUE(bench.ready());
  SimOptions options;
  options.mode = SimOptions::Mode::kScenario;
  options.trace = true;
  // An outcome the state rules out: after `open` the gripper holds nothing.
  const Scenario wrong_outcome = bench.ScenarioOf("first/pick/open stillClosed\n");
  options.scenario = &wrong_outcome;
  EXPECT_EQ(bench.Run("ScrewAssembly", options).end.kind, PathEnd::Kind::kStopped);
  // A decision the scenario does not name next.
  const Scenario wrong_path = bench.ScenarioOf("first/place/seat inContact\n");
  options.scenario = &wrong_path;
  EXPECT_EQ(bench.Run("ScrewAssembly", options).end.kind, PathEnd::Kind::kStopped);
  // A scenario that ends before the run does, and a malformed line.
  const Scenario too_short = bench.ScenarioOf("first/pick/grasp grasped\nthis is not a line\n");
  options.scenario = &too_short;
  EXPECT_EQ(bench.Run("ScrewAssembly", options).end.kind, PathEnd::Kind::kStopped);
  const std::vector<std::string> codes = bench.Codes();
  EXPECT_EQ(std::count(codes.begin(), codes.end(), "LR614"), 4) << testing::PrintToString(codes);
}

std::set<std::string> Paths(const SimulationReport& report) {
  std::set<std::string> paths;
  for (const ExploredPath& path : report.explored) {
    std::string text;
    for (const std::string& step : path.steps) text += step + " ";
    switch (path.end.kind) {
      case PathEnd::Kind::kOutcome: text += "=> " + path.end.outcome; break;
      case PathEnd::Kind::kCut: text += "=> cut"; break;
      case PathEnd::Kind::kStopped: text += "=> stopped"; break;
      case PathEnd::Kind::kStuck: text += "=> stuck"; break;
    }
    paths.insert(text);
  }
  return paths;
}

TEST(Simulation, ExhaustiveRunExploresEveryBranch) {
  Bench bench;
  ASSERT_TRUE(bench.ready());
  SimOptions options;
  options.record_paths = true;
  const SimulationReport report = bench.Run("TwoPushes", options);
  // `go` is decided (reached); both pushes branch.
  const std::set<std::string> expected = {
      "go:reached first:inContact => a",
      "go:reached first:noContact second:inContact => b",
      "go:reached first:noContact second:noContact => c",
  };
  EXPECT_EQ(Paths(report), expected);
  EXPECT_EQ(report.outcomes, (std::vector<std::string>{"a", "b", "c"}));
  // The merged exploration counts the same paths.
  const SimulationReport merged = bench.Run("TwoPushes", SimOptions{});
  EXPECT_EQ(merged.paths, 3u);
  EXPECT_EQ(merged.motions_checked, 3u);  // the motion from home and two pushes
}

TEST(Simulation, CycleLimitBoundsTheExploration) {
  Bench bench;
  ASSERT_TRUE(bench.ready());
  for (int k : {1, 2, 3}) {
    SimOptions options;
    options.record_paths = true;
    options.max_cycles = k;
    const SimulationReport report = bench.Run("RetryPush", options);
    // The push runs once, then the loop back to it at most K times; the path that would take
    // it once more is cut.
    std::set<std::string> expected;
    std::string prefix = "go:reached ";
    for (int repeat = 0; repeat <= k; ++repeat) {
      expected.insert(prefix + "push:inContact => done");
      prefix += "push:noContact ";
    }
    expected.insert(prefix + "=> cut");
    EXPECT_EQ(Paths(report), expected) << "K = " << k;
    const SimulationReport merged = bench.Run("RetryPush", SimOptions{.max_cycles = k});
    EXPECT_EQ(merged.paths, static_cast<std::uint64_t>(k + 1));
    EXPECT_EQ(merged.cut_paths, 1u);
  }
}

TEST(Simulation, HeldObjectCollidesWhereTheEmptyGripperDoesNot) {
  Bench bench;
  ASSERT_TRUE(bench.ready());
  KinematicCell& cell = bench.cell();
  const ObjectLayout empty = cell.InitialLayout();
  const auto grasp = cell.Solve("graspScrew", *cell.home(), empty);
  ASSERT_TRUE(grasp.reachable && grasp.collision_free);
  const int screw = cell.ObjectInGraspZone(grasp.q, empty);
  ASSERT_GE(screw, 0);
  EXPECT_EQ(cell.object_names()[screw], "screw");
  const ObjectLayout held = cell.Grasp(grasp.q, screw, empty);
  EXPECT_EQ(held.held, screw);
  // Above the fixture, 10 mm lower than `thread`: the fingers are clear, the screw is not.
  const auto thread = cell.Solve("thread", grasp.q, held);
  ASSERT_TRUE(thread.reachable && thread.collision_free);
  const MotionResult down = cell.Compliant(thread.q, 0.012, 0, 2, empty);
  ASSERT_EQ(down.verdict, MotionResult::Verdict::kFree);
  EXPECT_FALSE(down.stopped);
  const Joints& low = down.q_end;
  EXPECT_FALSE(cell.Clearance(low, empty).in_collision);
  const ClearanceResult with_screw = cell.Clearance(low, held);
  EXPECT_TRUE(with_screw.in_collision);
  EXPECT_EQ(std::set<std::string>({with_screw.body_a, with_screw.body_b}),
            std::set<std::string>({"screw", "fixture"}));
  // The same push holding the screw ends at the contact the workcell allows.
  const MotionResult push = cell.Compliant(thread.q, 0.012, 0, 2, held);
  EXPECT_EQ(push.verdict, MotionResult::Verdict::kFree);
  EXPECT_TRUE(push.stopped);
  EXPECT_NE(push.stop_reason.find("fixture"), std::string::npos) << push.stop_reason;
  // Released, the screw stays where it is: the robot leaves, the screw does not follow.
  const ObjectLayout released = cell.Release(push.q_end, held);
  EXPECT_EQ(released.held, -1);
  EXPECT_NEAR(released.poses[screw].position[2], cell.Tcp(push.q_end).position[2] - 0.0325, 1e-3);
  EXPECT_FALSE(cell.Clearance(*cell.home(), released).in_collision);
  EXPECT_EQ(cell.ObjectInGraspZone(push.q_end, released), screw);
  EXPECT_EQ(cell.ObjectInGraspZone(grasp.q, released), -1);  // nothing left where it was
}

TEST(Simulation, RunTimeStopsAreFindingsWithWitness) {
  Bench bench;
  ASSERT_TRUE(bench.ready());
  bench.Run("GraspTwice", SimOptions{});
  bench.Run("OpenWrongly", SimOptions{});
  std::map<std::string, const Diagnostic*> by_code;
  for (const Diagnostic& d : bench.sink.diagnostics()) by_code[std::string(Info(d.code).name)] = &d;
  ASSERT_TRUE(by_code.contains("LR612")) << testing::PrintToString(bench.Codes());
  ASSERT_TRUE(by_code.contains("LR613")) << testing::PrintToString(bench.Codes());
  std::vector<std::string> witness;
  for (const WitnessStep& step : by_code["LR612"]->witness) witness.push_back(step.label);
  EXPECT_EQ(witness, (std::vector<std::string>{"open:opened", "approach:reached",
                                               "descend:reached", "grasp:grasped", "again"}));
}

TEST(Simulation, WithoutHomeTheFirstMotionIsNotCheckedLR611) {
  Bench bench("tests/sim/models/cells/NoHomeCell.workcell");
  ASSERT_TRUE(bench.ready());
  const SimulationReport report = bench.Run("TwoPushes", SimOptions{});
  EXPECT_EQ(bench.Codes(), std::vector<std::string>{"LR611"});
  EXPECT_EQ(report.motions_unknown, 1u);
  EXPECT_EQ(report.paths, 3u);
}

TEST(Simulation, OutcomeNoPathReachesIsLR401AndUnknownTargetsAreLR616) {
  Bench bench("models/cells/LightbulbCell.workcell");
  ASSERT_TRUE(bench.ready());
  const SimulationReport twice = bench.Run("PickBulbTwice", SimOptions{});
  EXPECT_EQ(twice.outcomes, std::vector<std::string>{"failed"});
  EXPECT_EQ(bench.Codes(), std::vector<std::string>{"LR401"});
  // A skill whose poses only a caller assigns: its motions cannot be checked on their own.
  const SimulationReport alone = bench.Run("PlaceOverThread", SimOptions{});
  EXPECT_EQ(bench.Codes(), (std::vector<std::string>{"LR401", "LR616"}));
  EXPECT_EQ(alone.motions_checked, 0u);
  EXPECT_GT(alone.motions_unknown, 0u);
}

TEST(Simulation, CompliantMotionTurnsAboutTheAxisItsStereotypeNames) {
  Bench bench;
  ASSERT_TRUE(bench.ready());
  KinematicCell& cell = bench.cell();
  const ObjectLayout empty = cell.InitialLayout();
  const auto above = cell.Solve("aboveScrew", *cell.home(), empty);
  ASSERT_TRUE(above.reachable);
  const Placement start = cell.Tcp(above.q);
  const double angle = 10 * M_PI / 180;
  const Placement about_z = cell.Tcp(cell.Compliant(above.q, 0, angle, 2, empty).q_end);
  const Placement about_x = cell.Tcp(cell.Compliant(above.q, 0, angle, 0, empty).q_end);
  // The TCP stays where it is and turns by the angle, about different axes.
  for (const Placement& turned : {about_z, about_x}) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(turned.position[k], start.position[k], 2e-4);
    double dot = 0;
    for (int k = 0; k < 4; ++k) dot += turned.rotation[k] * start.rotation[k];
    EXPECT_NEAR(2 * std::acos(std::min(1.0, std::abs(dot))), angle, 1e-3);
  }
  double dot = 0;
  for (int k = 0; k < 4; ++k) dot += about_z.rotation[k] * about_x.rotation[k];
  EXPECT_LT(std::abs(dot), 0.9999);
}

// The trace `simulate --explore first --trace FILE` writes, from the pipeline's simulation.
std::string SimulateToTrace() {
  const std::string workcell = kSource + "/models/cells/ScrewCell.workcell";
  KinematicOptions options = KinematicOptionsFor(
      {kSource + "/models/assembly/screwing", kSource + "/models/assembly/common", workcell},
      {kSource + "/models"}, workcell);
  options.sim.mode = SimOptions::Mode::kFirst;
  const KinematicResult k = RunSimulation(options, "ScrewAssembly");
  EXPECT_TRUE(k.ok()) << k.problem_message;
  EXPECT_EQ(k.run->error_count(), 0u);
  if (!k.ok() || k.cell == nullptr || !k.cell->usable()) return {};
  return TraceJsonLines(k.simulations.front(), k.cell->joint_names());
}

TEST(Simulation, TraceIsDeterministicJsonLines) {
  const std::string a = SimulateToTrace();
  const std::string b = SimulateToTrace();
  EXPECT_EQ(a, b);
  std::istringstream lines(a);
  std::vector<nlohmann::json> parsed;
  for (std::string line; std::getline(lines, line);) parsed.push_back(nlohmann::json::parse(line));
  ASSERT_GE(parsed.size(), 3u);
  EXPECT_EQ(parsed.front()["kind"], "header");
  EXPECT_EQ(parsed.front()["joints"].size(), 7u);
  EXPECT_EQ(parsed.back()["kind"], "end");
  EXPECT_EQ(parsed.back()["outcome"], "assembled");
  const nlohmann::json& first = parsed[1];
  EXPECT_EQ(first["kind"], "step");
  EXPECT_EQ(first["chain"], nlohmann::json({"ScrewAssembly", "first", "pick", "open"}));
  for (const char* field : {"time", "action", "outcome", "joints", "tcp", "held", "clearance"}) {
    EXPECT_TRUE(first.contains(field)) << field;
  }
  EXPECT_EQ(first["tcp"]["quaternion"].size(), 4u);
}

// The simulated robot under a program driven by hand, step by step as generated code drives it
// (the generated C++ of the case studies runs on it in tests/codegen/generated_on_sim_test.cc).
TEST(SimulatedRobot, FollowsAProgramAndNamesWhereItLeavesThePath) {
  Bench bench;
  ASSERT_TRUE(bench.ready());
  SimOptions options;
  options.mode = SimOptions::Mode::kFirst;
  options.trace = true;
  SimulatedRobot robot(bench.program(), *bench.Model("ScrewAssembly"), bench.cell(), bench.sink, options);
  using Chain = std::vector<std::string_view>;
  const Chain open = {"ScrewAssembly", "first", "pick", "open"};
  for (std::size_t n = 1; n <= open.size(); ++n) robot.Started(Chain(open.begin(), open.begin() + n));
  robot.Executing(open);
  robot.Call("lbr.LBR.Gripper", "open", {});
  robot.Deciding(open);
  EXPECT_FALSE(robot.Call("lbr.LBR.Gripper", "holding", {}).AsBoolean());  // decided by the state
  robot.Finished(open, "opened");
  EXPECT_TRUE(robot.divergences().empty()) << robot.divergences().front();
  ASSERT_EQ(robot.report().trace.size(), 1u);
  EXPECT_EQ(robot.report().trace[0].outcome, "opened");
  EXPECT_EQ(robot.report().trace[0].kind, "release");
  EXPECT_EQ(robot.report().trace[0].call, "gripper.open");

  // The statechart runs `approach` next: a program that runs `descend` has left it.
  robot.Started({"ScrewAssembly", "first", "pick", "descend"});
  ASSERT_EQ(robot.divergences().size(), 1u);
  EXPECT_EQ(robot.divergences()[0],
            "the program starts `ScrewAssembly/first/pick/descend` where the statechart runs "
            "`ScrewAssembly/first/pick/approach`");
  // In `approach` (MoveTo), a linear motion is not the action's call.
  const Chain approach = {"ScrewAssembly", "first", "pick", "approach"};
  robot.Started(approach);
  robot.Executing(approach);
  robot.Call("lbr.LBR.Arm", "moveLinear",
             {lightrocks::Value::Of(lightrocks::Pose{"aboveScrew"}), lightrocks::Value::Of(0.25)});
  ASSERT_EQ(robot.divergences().size(), 2u);
  EXPECT_NE(robot.divergences()[1].find("where its action calls `moveTo`"), std::string::npos)
      << robot.divergences()[1];
  // The right call, with the program's own values, moves the simulated arm; `reached` reads true.
  robot.Call("lbr.LBR.Arm", "moveTo",
             {lightrocks::Value::Of(lightrocks::Pose{"aboveScrew"}), lightrocks::Value::Of(0.25)});
  robot.Deciding(approach);
  EXPECT_TRUE(robot.Call("lbr.LBR.Arm", "reached", {lightrocks::Value::Of(lightrocks::Pose{"aboveScrew"})}).AsBoolean());
  robot.Finished(approach, "reached");
  EXPECT_EQ(robot.divergences().size(), 2u);
  ASSERT_EQ(robot.report().trace.size(), 2u);
  EXPECT_EQ(robot.report().trace[1].kind, "ptp");
  EXPECT_GT(robot.report().trace[1].duration, 0);
}

// Readings the simulation does not know (a contact force, a travelled distance) are chosen so
// that the program's exits take the run's outcome: the first possible one, or the scenario's.
TEST(SimulatedRobot, ChoosesReadingsThatTakeTheRunsOutcome) {
  Bench bench;
  ASSERT_TRUE(bench.ready());
  const Scenario no_contact = bench.ScenarioOf("push noContact\npush inContact\n");
  for (const Scenario* scenario : {static_cast<const Scenario*>(nullptr), &no_contact}) {
    SimOptions options;
    options.mode = scenario ? SimOptions::Mode::kScenario : SimOptions::Mode::kFirst;
    options.scenario = scenario;
    options.trace = true;
    SimulatedRobot robot(bench.program(), *bench.Model("RetryPush"), bench.cell(), bench.sink, options);
    using Chain = std::vector<std::string_view>;
    const Chain go = {"RetryPush", "go"}, push = {"RetryPush", "push"};
    robot.Started({"RetryPush"});
    robot.Started(go);
    robot.Executing(go);
    robot.Call("lbr.LBR.Arm", "moveTo", {lightrocks::Value::Of(lightrocks::Pose{"aboveScrew"}), lightrocks::Value::Of(0.5)});
    robot.Deciding(go);
    ASSERT_TRUE(robot.Call("lbr.LBR.Arm", "reached", {lightrocks::Value::Of(lightrocks::Pose{"aboveScrew"})}).AsBoolean());
    robot.Finished(go, "reached");
    // The program's exits, as generated: inContact first, then noContact.
    auto run_push = [&] {
      robot.Started(push);
      robot.Executing(push);
      robot.Call("lbr.LBR.Arm", "pushUntilContact",
                 {lightrocks::Value::Of(0.005), lightrocks::Value::Of(10.0), lightrocks::Value::Of(2000.0)});
      robot.Deciding(push);
      const double force = robot.Call("lbr.LBR.Arm", "externalForce", {}).AsNumber();
      if (force >= 10.0) return std::string("inContact");
      const double travelled = robot.Call("lbr.LBR.Arm", "travelled", {}).AsNumber();
      const double force_again = robot.Call("lbr.LBR.Arm", "externalForce", {}).AsNumber();
      return travelled >= 0.005 && force_again < 10.0 ? std::string("noContact") : std::string("none");
    };
    std::vector<std::string> taken;
    for (int attempt = 0; attempt < 3 && robot.report().end.outcome.empty(); ++attempt) {
      taken.push_back(run_push());
      robot.Finished(push, taken.back());
    }
    EXPECT_TRUE(robot.divergences().empty()) << robot.divergences().front();
    const std::vector<std::string> expected =
        scenario ? std::vector<std::string>{"noContact", "inContact"} : std::vector<std::string>{"inContact"};
    EXPECT_EQ(taken, expected);
    EXPECT_EQ(robot.report().end.outcome, "done");
    // The program passed the models' own values, so its trace is the interpreter's.
    const SimulationReport interpreted = bench.Run("RetryPush", options);
    EXPECT_EQ(TraceJsonLines(robot.report(), bench.cell().joint_names()),
              TraceJsonLines(interpreted, bench.cell().joint_names()));
  }
}

}  // namespace
}  // namespace lr

namespace lr {
namespace {

TEST(Near, FixesTheIkBranchWhereverTheRobotComesFrom) {
  Bench bench("tests/sim/models/cells/NearCell.workcell");
  ASSERT_TRUE(bench.ready());
  KinematicCell& cell = bench.cell();
  const ObjectLayout layout = cell.InitialLayout();
  const Joints home = *cell.home();
  const KinematicCell::PoseSolution free = cell.Solve("front", home, layout);
  const KinematicCell::PoseSolution near = cell.Solve("frontOverShoulder", home, layout);
  ASSERT_TRUE(free.reachable && near.reachable) << free.why << near.why;
  // With `near`, the branch closest to those joints (joint 1 at 160°, joint 2 back), whatever
  // the start.
  const Joints wanted = {160 * M_PI / 180, -40 * M_PI / 180, 0, 80 * M_PI / 180, 0,
                         -60 * M_PI / 180, 0};
  EXPECT_NEAR(near.q[0], wanted[0], 0.35) << KinematicCell::Degrees(near.q);
  EXPECT_LT(near.q[1], 0) << KinematicCell::Degrees(near.q);
  EXPECT_NE(near.q, free.q) << KinematicCell::Degrees(free.q);
  const KinematicCell::PoseSolution again = cell.Solve("frontOverShoulder", free.q, layout);
  ASSERT_TRUE(again.reachable);
  EXPECT_EQ(again.q, near.q);
  // Both reach the same TCP (re-checked by FK).
  const Placement a = cell.Tcp(free.q), b = cell.Tcp(near.q);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.position[k], b.position[k], 1e-4);
  EXPECT_TRUE(cell.AtPose(near.q, *cell.FindPose("front")));
}

TEST(JointMargins, AreCheckedWhereThePathLeavesTheRobotNotOnlyInThePoseTable) {
  Bench bench("tests/sim/models/cells/NearCell.workcell");
  ASSERT_TRUE(bench.ready());
  KinematicCell& cell = bench.cell();
  // The pose table's configuration of `front`, solved from `home`, keeps every joint clear.
  const KinematicCell::PoseSolution table = cell.Solve("front", *cell.home(), cell.InitialLayout());
  ASSERT_TRUE(table.reachable && table.collision_free);
  EXPECT_TRUE(cell.TightJoints(table.q).empty()) << KinematicCell::Degrees(table.q);
  // Over the shoulder first, the linear motion to `front` stays on that branch and ends with
  // joint 1 at its limit: LR608 on the motion, with the joints where it ends.
  bench.Run("OverTheShoulder", SimOptions{});
  const Diagnostic* margin = nullptr;
  for (const Diagnostic& d : bench.sink.diagnostics()) {
    if (d.code == Code::LR608) margin = &d;
  }
  ASSERT_NE(margin, nullptr) << testing::PrintToString(bench.Codes());
  EXPECT_NE(margin->message.find("`again` reaches `front` with joint `iiwa_joint_1`"),
            std::string::npos)
      << margin->message;
  ASSERT_EQ(margin->joints.size(), 7u);
  EXPECT_GT(margin->joints[0], 165 * M_PI / 180);
  EXPECT_TRUE(cell.AtPose(margin->joints, *cell.FindPose("front")));
  const std::vector<std::string> codes = bench.Codes();
  EXPECT_EQ(std::count(codes.begin(), codes.end(), "LR608"), 1) << testing::PrintToString(codes);
}

}  // namespace
}  // namespace lr
