// Golden findings of the verification (pipeline/kinematic.h, what `lightrocks verify` runs) on
// the faulty workcells in models/examples/faulty, and the shipped case studies verifying clean
// on every simulated path. The command line's own behaviour is tests/cli's.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "pipeline/kinematic.h"
#include "reports/kinematic_tables.h"
#include "reports/location.h"
#include "reports/text_report.h"

namespace lr {
namespace {

// What the pipeline's verification (pipeline/kinematic.h) found, as a test reads it.
struct Outcome {
  int status;            // 1 with an error among the findings, else 0 (as `verify` exits)
  std::string findings;  // "path:line:col: severity[code]" lines
  std::string text;      // the findings and tables as `verify` prints them, for messages
  KinematicResult result;
};

// Runs `options`; the findings become "path:line:col: severity[code]" lines with the paths
// relative to the first of `prefixes` that starts them. Pulling code and place out of the
// findings keeps a failing test readable. The lines are grouped by prefix, in the pipeline's
// order within each: it orders files by their full path, so between two trees the order would
// depend on where the checkout lives.
Outcome RunVerify(const KinematicOptions& options, const std::vector<std::string>& prefixes) {
  Outcome outcome;
  outcome.result = RunVerification(options);
  const CheckRun& run = *outcome.result.run;
  outcome.status = run.error_count() > 0 ? 1 : 0;
  outcome.text = RenderText(run.diagnostics, run.models.sources) +
                 RenderVerifyTables(outcome.result.report) +
                 RenderSimulationTable(outcome.result.simulations);
  std::vector<std::string> by_prefix(prefixes.size());
  for (const Diagnostic& d : run.diagnostics) {
    const std::string line = FormatLocation(run.models.sources, d.span) + ": " +
                             std::string(SeverityName(d.severity)) + "[" +
                             std::string(Info(d.code).name) + "]";
    for (std::size_t i = 0; i < prefixes.size(); ++i) {
      if (line.rfind(prefixes[i], 0) == 0) {
        by_prefix[i] += line.substr(prefixes[i].size()) + "\n";
        break;
      }
    }
  }
  for (const std::string& group : by_prefix) outcome.findings += group;
  return outcome;
}

Outcome Verify(const std::string& workcell, const std::string& models) {
  return RunVerify(KinematicOptionsFor({std::string(LR_SOURCE_DIR) + "/" + models},
                                       {std::string(LR_SOURCE_DIR) + "/models"},
                                       std::string(LR_SOURCE_DIR) + "/" + workcell),
                   {std::string(LR_SOURCE_DIR) + "/"});
}

std::size_t MotionsChecked(const Outcome& outcome) {
  std::size_t checked = 0;
  for (const SimulationReport& r : outcome.result.simulations) checked += r.motions_checked;
  return checked;
}

std::size_t MotionsNotChecked(const Outcome& outcome) {
  std::size_t unchecked = 0;
  for (const SimulationReport& r : outcome.result.simulations) unchecked += r.motions_unknown;
  return unchecked;
}

bool HasCode(const Outcome& outcome, Code code) {
  for (const Diagnostic& d : outcome.result.run->diagnostics) {
    if (d.code == code) return true;
  }
  return false;
}

TEST(Verify, FaultyCellShowsEachPoseAndMotionFinding) {
  const Outcome outcome =
      Verify("models/examples/faulty/cells/FaultyCell.workcell",
             "models/examples/faulty/motions/Sweep.skill");
  EXPECT_EQ(outcome.status, 1);
  const std::string f = outcome.findings;
  auto has = [&](const std::string& what) { return f.find(what) != std::string::npos; };
  EXPECT_TRUE(has("models/assembly/sockets/ZeroForceSensor.action:8:5: error[LR609]")) << f;
  EXPECT_TRUE(has("models/examples/faulty/motions/Sweep.skill:21:29: error[LR603]")) << f;
  EXPECT_TRUE(has("models/examples/faulty/motions/Sweep.skill:22:27: error[LR601]")) << f;
  EXPECT_TRUE(has("models/examples/faulty/motions/Sweep.skill:23:25: error[LR602]")) << f;
  EXPECT_TRUE(has("models/examples/faulty/motions/Sweep.skill:24:25: warning[LR607]")) << f;
  EXPECT_TRUE(has("models/examples/faulty/motions/Sweep.skill:25:25: warning[LR608]")) << f;
  EXPECT_TRUE(has("models/examples/faulty/motions/Sweep.skill:27:28: error[LR605]")) << f;
  // A motion is not checked again when one of its ends is already a finding.
  EXPECT_FALSE(has("Sweep.skill:24:25: error[LR604]")) << f;
}

TEST(Verify, NoWayOutOfTheCageIsLR604) {
  const Outcome outcome = Verify("models/examples/faulty/cells/CagedCell.workcell",
                                 "models/examples/faulty/motions/Escape.skill");
  EXPECT_EQ(outcome.status, 1);
  // Into the closed cage from `home`, and out of it again: neither motion has a path.
  EXPECT_EQ(outcome.findings,
            "models/examples/faulty/motions/Escape.skill:12:29: error[LR604]\n"
            "models/examples/faulty/motions/Escape.skill:13:28: error[LR604]\n");
}

TEST(Verify, GraspWithNothingBetweenTheFingersIsLR606) {
  const Outcome empty = Verify("models/examples/faulty/cells/FaultyCell.workcell",
                               "models/examples/faulty/motions/GraspNothing.skill");
  EXPECT_EQ(empty.findings,
            "models/examples/faulty/motions/GraspNothing.skill:10:3: error[LR606]\n");
  // The near miss: the same clamp where the screw lies between the fingers.
  const Outcome held = Verify("models/cells/ScrewCell.workcell",
                              "models/examples/faulty/motions/ClampScrew.skill");
  EXPECT_EQ(held.status, 0) << held.text;
  EXPECT_EQ(held.findings, "");
}

TEST(Verify, BrokenRobotDescriptionIsLR610AtTheUrdfLine) {
  const Outcome outcome =
      Verify("models/examples/faulty/cells/BrokenCell.workcell", "models/examples/faulty/cells");
  EXPECT_EQ(outcome.status, 1);
  EXPECT_NE(outcome.findings.find("models/examples/faulty/robots/capsule_arm.urdf:7:17: error[LR610]"),
            std::string::npos)
      << outcome.findings;
}

// Faults only a path across the layers shows: each case study with one change, and the one
// finding it causes (models/examples/faulty/README.md, "Cross-layer findings").
TEST(Verify, ToolMountedOnTheRootVerifiesWithoutCrashing) {
  // Mounting on the root used to crash (exit 139): no joint lies between the root and the TCP.
  const Outcome outcome = Verify("models/examples/faulty/cells/RootMountCell.workcell",
                                 "models/assembly/screwing");
  EXPECT_EQ(outcome.status, 1);
  EXPECT_EQ(outcome.findings,
            "models/assembly/screwing/ScrewAssembly.process:6:9: warning[LR618]\n"
            "models/assembly/screwing/ScrewAssembly.process:15:32: error[LR601]\n"
            "models/assembly/screwing/ScrewAssembly.process:15:57: error[LR601]\n"
            "models/assembly/screwing/ScrewAssembly.process:15:84: error[LR601]\n"
            "models/assembly/screwing/ScrewAssembly.process:15:111: error[LR601]\n"
            "models/assembly/screwing/Screwing.skill:20:3: note[LR409]\n")
      << outcome.text;
  // The TCP is fixed 0.2 m in front of the base: that is all the "arm" reaches.
  EXPECT_NE(outcome.text.find("the arm reaches 0.312 m"), std::string::npos) << outcome.text;
}

TEST(Verify, CrossLayerFaultsAreFoundOnTheirPaths) {
  const struct {
    const char* cell;
    const char* models;
    const char* finding;
  } variants[] = {
      {"models/examples/faulty/crosslayer/cells/ScrewCellLowBar.workcell", "models/assembly/screwing",
       "models/assembly/screwing/ScrewAssembly.process:15:84: error[LR603]\n"
       "models/assembly/screwing/ScrewAssembly.process:17:94: error[LR603]\n"
       "models/assembly/screwing/Screwing.skill:20:3: note[LR409]\n"},
      {"models/examples/faulty/crosslayer/cells/StackCellLowTower4.workcell", "models/assembly/stacking",
       // The colliding placement, and (LR618) the motions it kept from being checked.
       "models/assembly/stacking/StackBlocks.process:4:9: warning[LR618]\n"
       "models/assembly/stacking/StackTower.task:38:61: error[LR602]\n"},
      {"models/cells/SocketCell.workcell",
       "models/examples/faulty/crosslayer/PlugSafetySocketsCopied.process",
       "models/examples/faulty/crosslayer/PlugSafetySocketsCopied.process:8:9: warning[LR618]\n"
       "models/examples/faulty/crosslayer/PlugSafetySocketsCopied.process:21:138: error[LR602]\n"},
      {"models/cells/LightbulbCell.workcell",
       "models/examples/faulty/crosslayer/ScrewInLightbulbReseat.process",
       "models/assembly/common/GraspPart.action:16:3: error[LR612]\n"},
  };
  for (const auto& variant : variants) {
    const Outcome outcome = Verify(variant.cell, variant.models);
    EXPECT_EQ(outcome.status, 1) << variant.cell;
    EXPECT_EQ(outcome.findings, variant.finding) << variant.cell << "\n" << outcome.text;
  }
}

TEST(Verify, EveryLbrCaseStudyVerifiesCleanInItsCell) {
  const std::pair<const char*, const char*> studies[] = {
      {"models/cells/ScrewCell.workcell", "models/assembly/screwing"},
      {"models/cells/StackCell.workcell", "models/assembly/stacking"},
      {"models/cells/SocketCell.workcell", "models/assembly/sockets"},
      {"models/cells/LightbulbCell.workcell", "models/assembly/lightbulb"},
  };
  for (const auto& [cell, models] : studies) {
    const Outcome outcome = Verify(cell, models);
    EXPECT_EQ(outcome.status, 0) << cell << "\n" << outcome.text;
    EXPECT_EQ(outcome.findings.find("error["), std::string::npos) << cell << outcome.findings;
    EXPECT_EQ(outcome.findings.find("warning["), std::string::npos) << cell << outcome.findings;
  }
}

// The suction-cup case study: two boxes from a conveyor into the two slots of a tray, every
// motion checked, nothing left unchecked.
TEST(Verify, ConveyorSuctionStudyVerifiesClean) {
  const Outcome outcome = Verify("models/cells/ConveyorCell.workcell", "models/assembly/conveyor");
  EXPECT_EQ(outcome.status, 0) << outcome.text;
  EXPECT_EQ(outcome.findings, "") << outcome.text;
  EXPECT_EQ(MotionsChecked(outcome), 12u) << outcome.text;
  EXPECT_EQ(MotionsNotChecked(outcome), 0u) << outcome.text;
}

// The pick pose of box 1 taught 15 mm above the box's top: the cup's face is not within 2 mm of
// any object, so the suck grasps nothing, and `Suck` has no outcome for that.
TEST(Verify, SuckingAboveTheBoxIsLR606AtTheGrasp) {
  const Outcome outcome =
      Verify("models/examples/faulty/conveyor/cells/ConveyorCellHighPick.workcell",
             "models/assembly/conveyor");
  EXPECT_EQ(outcome.status, 1);
  EXPECT_EQ(outcome.findings, "models/assembly/conveyor/PickBox.skill:16:3: error[LR606]\n")
      << outcome.text;
}

// Objects set down where they rest: each box is picked from its slot on the conveyor, set back
// into it and picked again. The two slots are the same geometry 150 mm apart, so box 1 and box 2
// must get the same verdict: clean (the regression was box 1 passing and box 2 failing).
TEST(Verify, BoxesSetBackIntoTheirSlotsArePickedAgainAlike) {
  const Outcome outcome =
      Verify("models/examples/faulty/conveyor/cells/TwoSlotConveyorCell.workcell",
             "models/examples/faulty/conveyor/ReturnBoxes.process");
  EXPECT_EQ(outcome.status, 0) << outcome.text;
  EXPECT_EQ(outcome.findings, "") << outcome.text;
  // All 24 motions were checked, and both boxes were grasped again from where they were set down.
  EXPECT_EQ(MotionsChecked(outcome), 24u) << outcome.text;
  EXPECT_EQ(MotionsNotChecked(outcome), 0u) << outcome.text;
  for (const std::string box : {"box1", "box2"}) {
    for (const char* round : {"First", "Again"}) {
      const std::string lift = box + round + "/pick/lift";
      const auto& motions = outcome.result.report.motions;
      const auto motion = std::find_if(motions.begin(), motions.end(),
                                       [&](const MotionRow& row) { return row.where == lift; });
      ASSERT_NE(motion, motions.end()) << lift << "\n" << outcome.text;
      EXPECT_EQ(motion->held, box) << lift;
      EXPECT_EQ(motion->verdict, MotionVerdict::kOk) << lift << ": " << MotionVerdictText(*motion);
    }
  }
}

// A tool mounted on a link the robot does not have: LR610 at the link's name, listing the
// robot's links and suggesting the closest (`iiwa_link_ee`, not the equally close
// `iiwa_link_0`, which the suggestion took before).
TEST(Verify, UnknownMountLinkIsLR610ListingTheRobotsLinks) {
  const std::string cell = "models/examples/faulty/cells/WrongMountCell.workcell";
  const Outcome outcome = Verify(cell, cell);
  EXPECT_EQ(outcome.status, 1);
  const std::string& text = outcome.text;
  const std::string at = std::string(LR_SOURCE_DIR) + "/" + cell + ":7:";
  EXPECT_NE(text.find(at + "67: error[LR610]: robot `iiwa14` has no link `iiwa_link_e` to mount "
                           "the tool on\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("note: its links are `iiwa_link_0`, `iiwa_link_1`, `iiwa_link_2`, "
                      "`iiwa_link_3`, `iiwa_link_4`, `iiwa_link_5`, `iiwa_link_6`, `iiwa_link_7` "
                      "and `iiwa_link_ee` ("),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("help: did you mean `iiwa_link_ee`?\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("error[LR6", text.find("error[LR610]") + 1), std::string::npos) << text;
}

}  // namespace
}  // namespace lr

// Poses that are not joint poses and numbers that are no numbers: each a finding with its place,
// and `verify` goes on (a Cartesian `home` crashed it with exit 139, a robot without moving
// joints with 139, a box of infinite size with FCL's assertion, exit 134).
namespace lr {
namespace {

namespace fs = std::filesystem;

// `verify` of `paths` with the workcell `cell` written to `dir/cells/NAME.workcell` (package
// `cells`, `dir` a model root beside models/), its findings as "path:line:col: severity[code]"
// lines, paths relative to the source folder or to `dir`.
Outcome VerifyWritten(const fs::path& dir, const std::string& name, const std::string& cell,
                      const std::vector<std::string>& paths) {
  fs::create_directories(dir / "cells");
  const fs::path workcell = dir / "cells" / (name + ".workcell");
  std::ofstream(workcell, std::ios::binary) << cell;
  std::vector<std::string> absolute;
  for (const std::string& path : paths) {
    absolute.push_back(fs::path(path).is_absolute() ? path : std::string(LR_SOURCE_DIR) + "/" + path);
  }
  return RunVerify(KinematicOptionsFor(absolute, {std::string(LR_SOURCE_DIR) + "/models", dir.string()},
                                       workcell.string()),
                   {std::string(LR_SOURCE_DIR) + "/", dir.string() + "/"});
}

fs::path ScratchDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("lr-verify-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// models/cells/ScrewCell.workcell as `workcell NAME` with its `home` line replaced.
std::string ScrewCellWithHome(const std::string& name, const std::string& home) {
  std::ifstream in(std::string(LR_SOURCE_DIR) + "/models/cells/ScrewCell.workcell");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::string robots = std::string(LR_SOURCE_DIR) + "/models/robots/";
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"workcell ScrewCell", "workcell " + name},
        {"\"../robots/", "\"" + robots},
        {"pose home joints (0 deg, 30 deg, 0 deg, -60 deg, 0 deg, 90 deg, 0 deg);", home}}) {
    EXPECT_NE(text.find(from), std::string::npos) << from;
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
      text.replace(at, from.size(), to);
    }
  }
  return text;
}

const std::vector<std::string> kScrewingAndHome = {"models/assembly/screwing",
                                                   "models/assembly/common/MoveHome.skill"};

TEST(VerifyWorkcellPoses, CartesianHomeIsSolvedByIkAndEveryRunStartsThere) {
  const fs::path dir = ScratchDir("cartesian-home");
  const std::string cell = ScrewCellWithHome(
      "CartesianHomeCell", "pose home at (0.5 m, 0 m, 1.4 m) rpy (180 deg, 0 deg, 180 deg);");
  const Outcome outcome = VerifyWritten(dir, "CartesianHomeCell", cell, kScrewingAndHome);
  EXPECT_EQ(outcome.status, 0) << outcome.text;
  EXPECT_EQ(outcome.findings, "models/assembly/screwing/Screwing.skill:20:3: note[LR409]\n")
      << outcome.text;
  // `@home` in MoveHome: the one solution, from zero joints; every motion checked from it.
  const auto& poses = outcome.result.report.poses;
  const auto home = std::find_if(poses.begin(), poses.end(),
                                 [](const PoseRow& row) { return row.pose == "home"; });
  ASSERT_NE(home, poses.end()) << outcome.text;
  EXPECT_EQ(home->verdict, PoseVerdict::kOk) << outcome.text;
  EXPECT_EQ(home->solved_from, PoseSource::kIkFromZeroJoints) << outcome.text;
  const auto& motions = outcome.result.report.motions;
  EXPECT_TRUE(std::any_of(motions.begin(), motions.end(),
                          [](const MotionRow& row) { return row.from == "home"; }))
      << outcome.text;
  ASSERT_EQ(outcome.result.simulations.size(), 2u) << outcome.text;  // ScrewAssembly and MoveHome
  for (const SimulationReport& simulation : outcome.result.simulations) {
    EXPECT_EQ(simulation.motions_unknown, 0u) << simulation.root;
  }
  EXPECT_FALSE(HasCode(outcome, Code::LR611)) << outcome.text;
  // Deterministic: the same IK answer, the same report.
  EXPECT_EQ(VerifyWritten(dir, "CartesianHomeCell", cell, kScrewingAndHome).text, outcome.text);
}

TEST(VerifyWorkcellPoses, UnreachableCartesianHomeIsOneLR601AtThePose) {
  const fs::path dir = ScratchDir("far-home");
  const Outcome outcome = VerifyWritten(
      dir, "FarHomeCell",
      ScrewCellWithHome("FarHomeCell",
                        "pose home at (3 m, 0 m, 1.4 m) rpy (180 deg, 0 deg, 180 deg);"),
      kScrewingAndHome);
  EXPECT_EQ(outcome.status, 1);
  // At the workcell's `home`, not once more at MoveHome's `@home`; no LR611 ("no `home`"): the
  // motions it leaves unchecked are LR618's.
  EXPECT_EQ(outcome.findings,
            "models/assembly/common/MoveHome.skill:4:7: warning[LR618]\n"
            "models/assembly/screwing/ScrewAssembly.process:6:9: warning[LR618]\n"
            "models/assembly/screwing/Screwing.skill:20:3: note[LR409]\n"
            "cells/FarHomeCell.workcell:16:3: error[LR601]\n")
      << outcome.text;
  EXPECT_NE(outcome.text.find("taught pose `home`, where every run starts, is unreachable: "
                              "3.003 m from the shoulder"),
            std::string::npos)
      << outcome.text;
}

// The 3-joint arm of tests/golden/cases/lr618_unchecked_motions with its task `Fetch` (to `@pick`,
// then to `@home`), in a workcell with `items` and the robot line `robot`.
Outcome VerifyArm(const std::string& name, const std::string& items,
                  const std::string& robot = "robot arm urdf \"../robots/arm.urdf\" base (0 m, "
                                             "0 m, 0.5 m);") {
  const fs::path dir = ScratchDir(name);
  const fs::path source = fs::path(LR_SOURCE_DIR) / "tests/golden/cases/lr618_unchecked_motions";
  fs::copy(source / "demo", dir / "demo", fs::copy_options::recursive);
  fs::copy(source / "robots", dir / "robots", fs::copy_options::recursive);
  // The same arm with every joint fixed.
  std::ifstream in(source / "robots/arm.urdf");
  std::stringstream urdf;
  urdf << in.rdbuf();
  std::string fixed = urdf.str();
  for (std::size_t at; (at = fixed.find("type=\"revolute\"")) != std::string::npos;) {
    fixed.replace(at, 15, "type=\"fixed\"");
  }
  std::ofstream(dir / "robots/fixed_arm.urdf") << fixed;
  const std::string cell =
      "package cells;\n\nimport demo.Robot;\n\nworkcell Cell {\n  " + robot +
      "\n  tool gripper urdf \"../robots/gripper.urdf\" mount tool0 tcp (0 m, 0 m, 0.09 m);\n" +
      items + "  bind Arm -> arm;\n}\n";
  return VerifyWritten(dir, "Cell", cell, {(dir / "demo").string()});
}

TEST(VerifyWorkcellPoses, HomeWithTheWrongJointCountIsLR610AndNoLR611) {
  const Outcome outcome = VerifyArm("home-count",
                                    "  pose home joints (0 deg, 0 deg);\n"
                                    "  pose pick joints (0 deg, 30 deg, 30 deg);\n");
  EXPECT_EQ(outcome.status, 1);
  // The motions to and from it are not checked (LR618 names it), not "targets left to the
  // model that uses it" (LR616).
  EXPECT_EQ(outcome.findings,
            "cells/Cell.workcell:8:20: error[LR610]\n"
            "demo/Fetch.task:3:6: warning[LR618]\n")
      << outcome.text;
  EXPECT_NE(outcome.text.find("pose `home` has 2 joint values; robot `arm` has 3 moving joints"),
            std::string::npos)
      << outcome.text;
}

TEST(VerifyWorkcellPoses, RobotWithoutMovingJointsIsLR610AtTheUrdf) {
  const Outcome outcome = VerifyArm(
      "no-moving-joints",
      "  pose home at (0.3 m, 0 m, 1.0 m) rpy (0 deg, 0 deg, 0 deg);\n"
      "  pose pick at (0.3 m, 0 m, 1.0 m) rpy (0 deg, 0 deg, 0 deg);\n",
      "robot arm urdf \"../robots/fixed_arm.urdf\" base (0 m, 0 m, 0.5 m);");
  EXPECT_EQ(outcome.status, 1) << outcome.text;
  EXPECT_EQ(outcome.findings, "cells/Cell.workcell:6:18: error[LR610]\n") << outcome.text;
  EXPECT_NE(outcome.text.find("robot `arm` has no moving joints on its chain to `tool0`"),
            std::string::npos)
      << outcome.text;
}

TEST(VerifyWorkcellPoses, NumbersThatAreNoFiniteNumbersAreLR610AtTheValue) {
  const Outcome outcome = VerifyArm(
      "not-finite",
      "  box wall size (1e308 m * 10, 1 m, 1 m) at (2 m, 0 m, 0 m);\n"
      "  sphere ball radius 0 m at (2 m, 0 m, 0 m);\n"
      "  pose home joints (0 deg, 0 deg, 0 deg);\n"
      "  pose pick joints (1e308 deg * 1000 - 1e308 deg * 1000, 30 deg, 30 deg);\n");
  EXPECT_EQ(outcome.status, 1) << outcome.text;
  EXPECT_EQ(outcome.findings,
            "cells/Cell.workcell:8:18: error[LR610]\n"
            "cells/Cell.workcell:9:22: error[LR610]\n"
            "cells/Cell.workcell:11:21: error[LR610]\n"
            "demo/Fetch.task:3:6: warning[LR618]\n")
      << outcome.text;
  for (const char* message : {"the size x of `wall` is not a finite number",
                              "the radius of `ball` is 0 m; it must be positive",
                              "joint value 1 of pose `pick` is not a finite number"}) {
    EXPECT_NE(outcome.text.find(message), std::string::npos) << message << "\n" << outcome.text;
  }
}

}  // namespace
}  // namespace lr
