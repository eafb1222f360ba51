// `--jobs` (VerifyOptions::jobs): the pose checks, the detour searches and the self-collision
// sampling of `verify` spread over threads, each with its own collision world, and the findings
// and tables are the same bytes for any number of jobs (docs/verification.md, "All cores").
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pipeline/check.h"
#include "pipeline/kinematic.h"
#include "reports/json_report.h"
#include "reports/kinematic_tables.h"
#include "reports/text_report.h"
#include "verification/verify.h"

namespace lr {
namespace {

const std::string kSource = LR_SOURCE_DIR;

struct Rendered {
  std::string text;  // findings and tables as `--format text` writes them
  std::string json;  // findings as `--format json` writes them
  KinematicCell::SolveStats solves;
};

Rendered Verify(const std::string& workcell, const std::string& models, std::size_t jobs) {
  KinematicOptions options =
      KinematicOptionsFor({kSource + "/" + models}, {kSource + "/models"}, kSource + "/" + workcell);
  options.verify.jobs = jobs;
  const KinematicResult k = RunVerification(options);
  const CheckRun& run = *k.run;
  Rendered rendered;
  rendered.text = RenderText(run.diagnostics, run.models.sources) + RenderVerifyTables(k.report) +
                  RenderSimulationTable(k.simulations);
  rendered.json = RenderJson(run.diagnostics, run.models.sources, run.requested_files);
  if (k.cell != nullptr && k.cell->usable()) rendered.solves = k.cell->solve_stats();
  return rendered;
}

// The shipped case studies in their workcells, and the faulty cells whose motions need detours
// (LR603), find none (LR604), or whose poses collide, are unreachable or sit near limits.
const std::vector<std::pair<std::string, std::string>> kCases = {
    {"models/cells/ScrewCell.workcell", "models/assembly/screwing"},
    {"models/cells/StackCell.workcell", "models/assembly/stacking"},
    {"models/cells/SocketCell.workcell", "models/assembly/sockets"},
    {"models/cells/LightbulbCell.workcell", "models/assembly/lightbulb"},
    {"models/cells/ConveyorCell.workcell", "models/assembly/conveyor"},
    {"models/examples/faulty/cells/FaultyCell.workcell", "models/examples/faulty/motions/Sweep.skill"},
    {"models/examples/faulty/cells/CagedCell.workcell", "models/examples/faulty/motions/Escape.skill"},
    {"models/examples/faulty/crosslayer/cells/ScrewCellLowBar.workcell", "models/assembly/screwing"},
    {"models/examples/faulty/conveyor/cells/TwoSlotConveyorCell.workcell",
     "models/examples/faulty/conveyor/ReturnBoxes.process"},
};

TEST(VerifyJobs, FindingsAndTablesAreTheSameBytesForOneTwoAndThreeJobs) {
  bool saw_detour = false, saw_no_path = false;
  for (const auto& [cell, models] : kCases) {
    const Rendered one = Verify(cell, models, 1);
    ASSERT_NE(one.text.find("| pose |"), std::string::npos) << cell << "\n" << one.text;
    saw_detour = saw_detour || one.text.find("error[LR603]") != std::string::npos;
    saw_no_path = saw_no_path || one.text.find("error[LR604]") != std::string::npos;
    for (const std::size_t jobs : {std::size_t{2}, std::size_t{3}}) {
      const Rendered many = Verify(cell, models, jobs);
      EXPECT_EQ(many.text, one.text) << cell << " with " << jobs << " jobs";
      EXPECT_EQ(many.json, one.json) << cell << " with " << jobs << " jobs";
      // Solved ahead on other threads, each IK question is still solved once, where one
      // thread solves it (the first run that notes the detours asks them again: `reused`).
      EXPECT_EQ(many.solves.solved, one.solves.solved) << cell << " with " << jobs << " jobs";
    }
  }
  // The cases exercise the deferred detour searches, found and not found.
  EXPECT_TRUE(saw_detour);
  EXPECT_TRUE(saw_no_path);
}

}  // namespace
}  // namespace lr
