// Generated C++ on the simulation (issue 7): the C++ that `lightrocks generate --target cpp`
// writes for the four LBR case studies (at build time, tests/CMakeLists.txt) runs in their
// workcells through the generated robot API forwarders and lr::SimulatedRobot. Its trace must
// equal the interpreter's trace for the same scenario, byte for byte.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "pipeline/check.h"
#include "lightrocks_models.h"
#include "lightrocks_robot_api.h"
#include "sim/scenario.h"
#include "sim/simulated_robot.h"
#include "sim/simulation.h"
#include "sim/trace.h"
#include "verification/verify.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
const std::string kSource = LR_SOURCE_DIR;

struct Study {
  std::string root;       // the process
  std::string qualified;  // its qualified name, for lightrocks_models::RunModel
  std::string workcell;   // in models/cells
};

const Study kScrewing{"ScrewAssembly", "assembly.screwing.ScrewAssembly", "ScrewCell.workcell"};
const Study kStacking{"StackBlocks", "assembly.stacking.StackBlocks", "StackCell.workcell"};
const Study kSockets{"PlugSafetySockets", "assembly.sockets.PlugSafetySockets", "SocketCell.workcell"};
const Study kLightbulb{"ScrewInLightbulb", "assembly.lightbulb.ScrewInLightbulb", "LightbulbCell.workcell"};

// The shipped models and one workcell, checked and built.
class Cell {
 public:
  explicit Cell(const Study& study) {
    run_ = RunCheck(CheckOptionsFor({kSource + "/models/assembly", kSource + "/models/lbr",
                                     kSource + "/models/domain", kSource + "/models/cells/" + study.workcell},
                                    {kSource + "/models"}));
    for (std::size_t i = 0; i < run_->models.files.size(); ++i) {
      const ModelSymbol* model = run_->symbols->ModelOfFile(i);
      if (model != nullptr && model->kind == ast::ModelKind::kWorkcell &&
          fs::path(run_->models.files[i].display_path).filename() == study.workcell) {
        cell_ = BuildKinematicCell(*run_->program, *model, run_->models.sources, sink, {});
      }
    }
    for (const ModelSymbol& model : run_->symbols->models()) {
      if (model.name == study.root) root_ = &model;
    }
  }
  bool ready() const { return cell_ != nullptr && cell_->usable() && root_ != nullptr; }
  const Program& program() const { return *run_->program; }
  const ModelSymbol& root() const { return *root_; }
  KinematicCell& cell() { return *cell_; }
  Scenario ScenarioOf(const std::string& text) {
    const FileId file = run_->models.sources.Add("test.scenario", text);
    return ParseScenario(run_->models.sources, file, sink);
  }
  DiagnosticSink sink;

 private:
  std::unique_ptr<CheckRun> run_;
  std::unique_ptr<KinematicCell> cell_;
  const ModelSymbol* root_ = nullptr;
};

SimOptions OptionsFor(const Scenario* scenario) {
  SimOptions options;
  options.mode = scenario != nullptr ? SimOptions::Mode::kScenario : SimOptions::Mode::kFirst;
  options.scenario = scenario;
  options.trace = true;
  return options;
}

struct GeneratedRun {
  std::string trace;  // JSON lines
  std::string outcome;  // what the generated root returned, or "stopped: …"
  std::vector<std::string> divergences;
  std::size_t steps = 0;
};

// Runs the generated root on `api` (the simulated robot, or something in front of it).
GeneratedRun RunGenerated(Cell& cell, const Study& study, SimulatedRobot& robot, lightrocks::RobotApi& api) {
  lightrocks_robot_api::Forwarders forwarders(api);
  const lightrocks_models::Devices devices = forwarders.devices();
  lightrocks::Engine engine(&robot);
  GeneratedRun run;
  try {
    run.outcome = std::string(engine.Run(study.root, [&]() -> std::string_view {
      const auto outcome = lightrocks_models::RunModel(study.qualified, engine, devices);
      return outcome ? *outcome : std::string_view("(not generated)");
    }));
  } catch (const lightrocks::Stopped& stopped) {
    run.outcome = std::string("stopped: ") + stopped.what();
  }
  run.trace = TraceJsonLines(robot.report(), cell.cell().joint_names());
  run.divergences = robot.divergences();
  run.steps = robot.report().trace.size();
  return run;
}

// Runs the interpreter and the generated program in the same mode; returns the common trace.
std::string ExpectSameTrace(const Study& study, const std::string& scenario_text) {
  Cell cell(study);
  EXPECT_TRUE(cell.ready());
  if (!cell.ready()) return {};
  const Scenario scenario = cell.ScenarioOf(scenario_text);
  const Scenario* given = scenario_text.empty() ? nullptr : &scenario;
  const SimulationReport interpreted = Simulate(cell.program(), cell.root(), cell.cell(), cell.sink, OptionsFor(given));
  EXPECT_EQ(interpreted.end.kind, PathEnd::Kind::kOutcome) << "the interpreter's run must reach an outcome";
  SimulatedRobot robot(cell.program(), cell.root(), cell.cell(), cell.sink, OptionsFor(given));
  const GeneratedRun generated = RunGenerated(cell, study, robot, robot);
  EXPECT_TRUE(generated.divergences.empty()) << generated.divergences.front();
  EXPECT_EQ(generated.outcome, interpreted.end.outcome);
  EXPECT_GT(generated.steps, 5u);
  EXPECT_EQ(generated.trace, TraceJsonLines(interpreted, cell.cell().joint_names()));
  for (const Diagnostic& d : cell.sink.diagnostics()) ADD_FAILURE() << Info(d.code).name << ": " << d.message;
  return generated.trace;
}

TEST(GeneratedOnSimulation, ScrewingFirstOutcomesGiveTheInterpretersTrace) { ExpectSameTrace(kScrewing, ""); }
TEST(GeneratedOnSimulation, StackingFirstOutcomesGiveTheInterpretersTrace) { ExpectSameTrace(kStacking, ""); }
TEST(GeneratedOnSimulation, SocketsFirstOutcomesGiveTheInterpretersTrace) { ExpectSameTrace(kSockets, ""); }
TEST(GeneratedOnSimulation, LightbulbFirstOutcomesGiveTheInterpretersTrace) { ExpectSameTrace(kLightbulb, ""); }

TEST(GeneratedOnSimulation, ScrewingRetryScenarioGivesTheInterpretersTrace) {
  // A missed grasp, the retry, and a spin that needs the second try: readings of torque and
  // rotation the simulation does not know are chosen so that the generated exits agree.
  const std::string trace = ExpectSameTrace(kScrewing,
                                            "first/pick/grasp missed\n"
                                            "retry/pick/grasp grasped\n"
                                            "retry/place/seat inContact\n"
                                            "retry/screwing/spin notTightened\n"
                                            "retry/screwing/spin tightened\n");
  for (const char* taken : {"\"outcome\":\"missed\"", "\"outcome\":\"notTightened\"", "\"outcome\":\"closed\""}) {
    EXPECT_NE(trace.find(taken), std::string::npos) << taken;
  }
}

// A robot API in front of the simulation that misreads one sensor: the generated program then
// leaves the statechart's path, and the comparison must show it.
class MisreadingApi final : public lightrocks::RobotApi {
 public:
  explicit MisreadingApi(lightrocks::RobotApi& inner) : inner_(inner) {}
  lightrocks::Value Call(std::string_view interface, std::string_view method,
                         const std::vector<lightrocks::Value>& arguments) override {
    lightrocks::Value value = inner_.Call(interface, method, arguments);
    if (method == "holds") value = lightrocks::Value::Of(false);  // the grip never holds
    return value;
  }

 private:
  lightrocks::RobotApi& inner_;
};

TEST(GeneratedOnSimulation, AProgramThatLeavesThePathIsCaught) {
  Cell cell(kScrewing);
  ASSERT_TRUE(cell.ready());
  const SimulationReport interpreted = Simulate(cell.program(), cell.root(), cell.cell(), cell.sink, OptionsFor(nullptr));
  SimulatedRobot robot(cell.program(), cell.root(), cell.cell(), cell.sink, OptionsFor(nullptr));
  MisreadingApi misreading(robot);
  const GeneratedRun generated = RunGenerated(cell, kScrewing, robot, misreading);
  ASSERT_FALSE(generated.divergences.empty());
  EXPECT_NE(generated.divergences.front().find("finishes with `missed`, the run takes `grasped`"), std::string::npos)
      << generated.divergences.front();
  EXPECT_NE(generated.trace, TraceJsonLines(interpreted, cell.cell().joint_names()));
}

}  // namespace
}  // namespace lr
