// Golden findings of `lightrocks verify` on the faulty workcells in models/examples/faulty, and
// the shipped case studies verifying clean on every simulated path.
#include <gtest/gtest.h>

#include <sstream>

#include "cli/commands.h"
#include "reports/location.h"

namespace lr {
namespace {

struct Outcome {
  int status;
  std::string findings;  // "path:line:col: severity[code]" lines
  std::string text;
};

Outcome Verify(const std::string& workcell, const std::string& models) {
  VerifyCommandOptions options;
  options.check.check.paths = {std::string(LR_SOURCE_DIR) + "/" + models};
  options.check.check.roots = {std::string(LR_SOURCE_DIR) + "/models"};
  options.check.check.workcell = std::string(LR_SOURCE_DIR) + "/" + workcell;
  options.check.format = OutputFormat::kJson;
  std::ostringstream out, err;
  Outcome outcome;
  outcome.status = RunVerifyCommand(options, out, err);
  outcome.text = out.str() + err.str();
  // Pull code and place out of the JSON text without a JSON dependency here: the text format
  // is easier to read in a failing test.
  options.check.format = OutputFormat::kText;
  std::ostringstream text;
  RunVerifyCommand(options, text, err);
  std::istringstream lines(text.str());
  const std::string prefix = std::string(LR_SOURCE_DIR) + "/";
  for (std::string line; std::getline(lines, line);) {
    const auto bracket = line.find("]: ");
    if (bracket == std::string::npos || line.rfind(prefix, 0) != 0) continue;
    outcome.findings += line.substr(prefix.size(), bracket + 1 - prefix.size()) + "\n";
  }
  return outcome;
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
  EXPECT_NE(outcome.text.find("\"motions_checked\": 12,"), std::string::npos) << outcome.text;
  EXPECT_NE(outcome.text.find("\"motions_not_checked\": 0,"), std::string::npos) << outcome.text;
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
  EXPECT_NE(outcome.text.find("\"motions_checked\": 24,"), std::string::npos) << outcome.text;
  EXPECT_NE(outcome.text.find("\"motions_not_checked\": 0,"), std::string::npos) << outcome.text;
  for (const std::string box : {"box1", "box2"}) {
    for (const char* round : {"First", "Again"}) {
      const std::string lift = "\"action\": \"" + box + round + "/pick/lift\"";
      const auto at = outcome.text.find(lift);
      ASSERT_NE(at, std::string::npos) << lift << "\n" << outcome.text;
      const std::string motion = outcome.text.substr(at, outcome.text.find('}', at) - at);
      EXPECT_NE(motion.find("\"held\": \"" + box + "\""), std::string::npos) << motion;
      EXPECT_NE(motion.find("\"verdict\": \"ok\""), std::string::npos) << motion;
    }
  }
}

}  // namespace
}  // namespace lr
