// Fixes (Diagnostic::fix, docs/decisions.md "Fixes"): a finding whose help proposes one concrete
// edit carries that edit, and applying it removes the finding and adds no error. Each code with
// a fix has a small model here: the fix's title and the text after the edit are compared, then
// the edited text is checked again. Three sweeps apply every fix the checker proposes: on the
// golden cases, on the faulty examples, and on seeded single mutations of the shipped models
// (as tests/analysis/mutation_test.cc, with mistakes that have a fix: a letter swapped or
// dropped, an import removed, a unit misspelt); each prints how many fixes held.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "frontend/lexer.h"
#include "frontend/overlays.h"
#include "pipeline/check.h"
#include "reports/sarif_report.h"
#include "tests/analysis/golden.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = fs::path(LR_SOURCE_DIR);
const fs::path kLibrary = kSource / "tests/golden/lib";
// The models of a test live in memory (SourceOverlays) under a folder that does not exist.
const fs::path kRoot = fs::temp_directory_path() / "lr-fix-test-models-in-memory";

using Files = std::map<std::string, std::string>;  // path relative to kRoot → text

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string Apply(std::string_view text, const Fix& fix) {
  std::string result(text);
  result.replace(fix.span.begin, fix.span.end - fix.span.begin, fix.replacement);
  return result;
}

// `text` with the first `from` replaced by `to` (the expected result of an edit).
std::string Edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "`" << from << "` is not in the model";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

using Key = std::pair<Code, std::string>;  // a finding, wherever it is

Key KeyOf(const Diagnostic& d) { return {d.code, d.message}; }

std::map<Key, int> Count(const std::vector<Diagnostic>& diagnostics, bool errors_only) {
  std::map<Key, int> counts;
  for (const Diagnostic& d : diagnostics) {
    if (!errors_only || d.severity == Severity::kError) ++counts[KeyOf(d)];
  }
  return counts;
}

std::string Describe(const Diagnostic& d) {
  return std::string(Info(d.code).name) + " " + d.message;
}

// A check: its options and the overlays they point to.
struct Models {
  CheckOptions options;
  SourceOverlays overlays;
};

// What applying one fix did.
struct Applied {
  bool gone = false;                    // one finding fewer with the fixed one's code and message
  std::vector<std::string> new_errors;  // errors that were not there (or not as often) before
  std::string text;                     // the edited file
  std::string path;
};

Applied ApplyAndCheck(const Models& setup, const CheckRun& before, const Diagnostic& d) {
  const SourceFile& file = before.models.sources.file(d.fix->span.file);
  Applied applied;
  applied.path = file.path();
  applied.text = Apply(file.text(), *d.fix);
  SourceOverlays overlays = setup.overlays;
  overlays.Set(file.path(), applied.text);
  CheckOptions options = setup.options;
  options.overlays = &overlays;
  const std::unique_ptr<CheckRun> after = RunCheck(options);
  const std::map<Key, int> all_before = Count(before.diagnostics, false);
  const std::map<Key, int> all_after = Count(after->diagnostics, false);
  const auto count = [](const std::map<Key, int>& counts, const Key& key) {
    const auto it = counts.find(key);
    return it == counts.end() ? 0 : it->second;
  };
  applied.gone = count(all_after, KeyOf(d)) < count(all_before, KeyOf(d));
  const std::map<Key, int> errors_before = Count(before.diagnostics, true);
  for (const auto& [key, n] : Count(after->diagnostics, true)) {
    if (n > count(errors_before, key)) {
      applied.new_errors.push_back(std::string(Info(key.first).name) + " " + key.second);
    }
  }
  return applied;
}

Models InMemory(const Files& files, const std::string& workcell = {}) {
  Models setup;
  for (const auto& [path, text] : files) setup.overlays.Set((kRoot / path).string(), text);
  setup.options = CheckOptionsFor({kRoot.string()}, {kRoot.string(), kLibrary.string()},
                                  workcell.empty() ? std::string() : (kRoot / workcell).string());
  return setup;
}

std::unique_ptr<CheckRun> CheckModels(const Models& setup) {
  CheckOptions options = setup.options;
  options.overlays = &setup.overlays;
  return RunCheck(options);
}

// The first finding with `code` (and `message_part` in its message) carries a fix titled
// `title` that turns `file` into `expected`; checked again, the finding is gone and no error is
// new.
void ExpectFix(const Files& files, Code code, const std::string& title, const std::string& file,
               const std::string& expected, const std::string& message_part = {},
               const std::string& workcell = {}) {
  const Models setup = InMemory(files, workcell);
  const std::unique_ptr<CheckRun> run = CheckModels(setup);
  const Diagnostic* found = nullptr;
  for (const Diagnostic& d : run->diagnostics) {
    if (d.code == code && d.message.find(message_part) != std::string::npos) {
      found = &d;
      break;
    }
  }
  std::string all;
  for (const Diagnostic& d : run->diagnostics) all += "  " + Describe(d) + "\n";
  ASSERT_NE(found, nullptr) << "no " << Info(code).name << " among\n" << all;
  ASSERT_TRUE(found->fix.has_value())
      << Describe(*found) << " has no fix; help: " << found->help.value_or("(none)");
  EXPECT_EQ(found->fix->title, title);
  const Applied applied = ApplyAndCheck(setup, *run, *found);
  EXPECT_EQ(fs::path(applied.path), kRoot / file);
  EXPECT_EQ(applied.text, expected);
  EXPECT_TRUE(applied.gone) << Describe(*found) << " is still there after the fix";
  for (const std::string& error : applied.new_errors) ADD_FAILURE() << "new error: " << error;
}

const Diagnostic* FindCode(const std::vector<Diagnostic>& ds, Code code) {
  for (const Diagnostic& d : ds) {
    if (d.code == code) return &d;
  }
  return nullptr;
}

// ---------------------------------------------------------------------------------------------
// The models of the tests: the golden library (common.Move, common.Grip, common.Open,
// robot.Robot) and a skill of the package `demo`.

const std::string kPick =
    "package demo;\n"
    "\n"
    "import common.*;\n"
    "\n"
    "skill Pick {\n"
    "  outcomes picked, missed;\n"
    "\n"
    "  Move approach;\n"
    "  Grip grip;\n"
    "\n"
    "  start -> approach (target = @above);\n"
    "  approach -> grip;\n"
    "  grip:closed -> picked;\n"
    "  grip:empty -> missed;\n"
    "}\n";

const std::string kTurn =
    "package demo;\n"
    "\n"
    "import robot.Robot;\n"
    "\n"
    "action Turn {\n"
    "  parameters {\n"
    "    Arm arm;\n"
    "    Angle angle = 90 deg;\n"
    "  }\n"
    "  execution {\n"
    "    arm.spin(angle, 2 Nm);\n"
    "  }\n"
    "  exit done: arm.torque() >= 1 Nm;\n"
    "}\n";

TEST(Fix, CleanModelsHaveNoFindings) {
  const auto run = CheckModels(InMemory({{"demo/Pick.skill", kPick}, {"demo/Turn.action", kTurn}}));
  for (const Diagnostic& d : run->diagnostics) ADD_FAILURE() << Describe(d);
}

// --- Lexer and loader ---------------------------------------------------------------------------

TEST(Fix, LR004UnitSpelling) {
  const std::string text = Edited(kTurn, "2 Nm)", "2 Nmm)");
  ExpectFix({{"demo/Turn.action", text}}, Code::LR004, "replace `Nmm` with `Nm`",
            "demo/Turn.action", kTurn);
}

TEST(Fix, LR001SingleAmpersand) {
  const std::string fixed =
      Edited(kTurn, "exit done: arm.torque() >= 1 Nm;", "exit done: arm.torque() >= 1 Nm && true;");
  ExpectFix({{"demo/Turn.action", Edited(fixed, "&&", "&")}}, Code::LR001, "write `&&`",
            "demo/Turn.action", fixed);
}

TEST(Fix, LR003ChainedComparison) {
  const std::string fixed =
      Edited(kTurn, "arm.torque() >= 1 Nm;", "1 Nm <= arm.torque() && arm.torque() < 3 Nm;");
  ExpectFix({{"demo/Turn.action", Edited(fixed, " && arm.torque()", "")}}, Code::LR003,
            "insert `&& arm.torque()`", "demo/Turn.action", fixed);
}

TEST(Fix, LR003SemicolonAtTheEndOfTheLine) {
  ExpectFix({{"demo/Pick.skill", Edited(kPick, "Grip grip;", "Grip grip")}}, Code::LR003, "add `;`",
            "demo/Pick.skill", kPick);
}

TEST(Fix, LR005RenamesTheModelAfterItsFile) {
  ExpectFix({{"demo/Pick.skill", Edited(kPick, "skill Pick", "skill PickPart")}}, Code::LR005,
            "rename the model to `Pick`", "demo/Pick.skill", kPick);
}

TEST(Fix, LR005FileExtensionHasNoFix) {
  const auto run = CheckModels(InMemory({{"demo/Pick.task", kPick}}));
  const Diagnostic* d = FindCode(run->diagnostics, Code::LR005);
  ASSERT_NE(d, nullptr);
  EXPECT_FALSE(d->fix.has_value()) << "renaming a file is no edit of its text";
}

TEST(Fix, LR006WritesThePackage) {
  ExpectFix({{"demo/Pick.skill", Edited(kPick, "package demo;", "package demos;")}}, Code::LR006,
            "write `package demo;`", "demo/Pick.skill", kPick);
}

TEST(Fix, LR006AddsThePackage) {
  ExpectFix({{"demo/Pick.skill", Edited(kPick, "package demo;\n\n", "")}}, Code::LR006,
            "add `package demo;`", "demo/Pick.skill",
            "package demo;\n" + Edited(kPick, "package demo;\n\n", ""));
}

// --- Names and imports -------------------------------------------------------------------------

TEST(Fix, LR101ModelDidYouMeanIsTheVisibleSimpleName) {
  ExpectFix({{"demo/Pick.skill", Edited(kPick, "Grip grip;", "Gripp grip;")}}, Code::LR101,
            "replace `Gripp` with `Grip`", "demo/Pick.skill", kPick);
}

TEST(Fix, LR101ModelDidYouMeanIsQualifiedWhenNotImported) {
  const std::string text =
      Edited(Edited(kPick, "import common.*;", "import common.Move;"), "Grip grip;", "Gripp grip;");
  ExpectFix({{"demo/Pick.skill", text}}, Code::LR101, "replace `Gripp` with `common.Grip`",
            "demo/Pick.skill", Edited(text, "Gripp grip;", "common.Grip grip;"));
}

TEST(Fix, LR101AddsTheMissingImportAfterTheLastOne) {
  const std::string text = Edited(kPick, "import common.*;", "import common.Move;");
  ExpectFix(
      {{"demo/Pick.skill", text}}, Code::LR101, "add `import common.Grip;`", "demo/Pick.skill",
      Edited(text, "import common.Move;", "import common.Move;\nimport common.Grip;"), "`Grip`");
}

TEST(Fix, LR101AddsTheMissingImportAfterThePackage) {
  const std::string text = Edited(
      Edited(Edited(kPick, "import common.*;\n\n", ""), "Move approach;", "common.Move approach;"),
      "Grip grip;", "common.Grip grip;");
  const std::string missing = Edited(text, "common.Grip grip;", "Grip grip;");
  ExpectFix({{"demo/Pick.skill", missing}}, Code::LR101, "add `import common.Grip;`",
            "demo/Pick.skill",
            Edited(missing, "package demo;\n", "package demo;\n\nimport common.Grip;\n"));
}

TEST(Fix, LR101AddsTheImportOfAnInterface) {
  const std::string text = Edited(kTurn, "import robot.Robot;\n\n", "");
  ExpectFix({{"demo/Turn.action", text}}, Code::LR101, "add `import robot.Robot;`",
            "demo/Turn.action", kTurn);
}

TEST(Fix, LR101InterfaceDidYouMean) {
  ExpectFix({{"demo/Turn.action", Edited(kTurn, "Arm arm;", "Amr arm;")}}, Code::LR101,
            "replace `Amr` with `Arm`", "demo/Turn.action", kTurn);
}

TEST(Fix, LR101InterfaceDidYouMeanIsQualifiedWhenNotImported) {
  // `Gripper` is declared in `robot.Robot`, which this file does not import.
  const std::string text = Edited(
      Edited(Edited(kTurn, "import robot.Robot;\n\n", ""), "Arm arm;", "robot.Robot.Arm arm;"),
      "Angle angle = 90 deg;", "Angle angle = 90 deg;\n    Griper hand;");
  ExpectFix({{"demo/Turn.action", text}}, Code::LR101,
            "replace `Griper` with `robot.Robot.Gripper`", "demo/Turn.action",
            Edited(text, "Griper", "robot.Robot.Gripper"));
}

TEST(Fix, LR101QuantityTypeDidYouMean) {
  ExpectFix({{"demo/Turn.action", Edited(kTurn, "Angle angle", "Angel angle")}}, Code::LR101,
            "replace `Angel` with `Angle`", "demo/Turn.action", kTurn);
}

TEST(Fix, LR107ImportDidYouMean) {
  const std::string text =
      Edited(kPick, "import common.*;", "import common.Move;\nimport common.Grip;");
  ExpectFix({{"demo/Pick.skill", Edited(text, "common.Grip;", "common.Gripp;")}}, Code::LR107,
            "replace `common.Gripp` with `common.Grip`", "demo/Pick.skill", text);
}

TEST(Fix, LR107WildcardOfAModel) {
  const std::string text =
      Edited(kPick, "import common.*;", "import common.Move;\nimport common.Grip;");
  ExpectFix({{"demo/Pick.skill", Edited(text, "common.Grip;", "common.Grip.*;")}}, Code::LR107,
            "write `import common.Grip;`", "demo/Pick.skill", text);
}

TEST(Fix, LR107ImportOfAPackage) {
  ExpectFix({{"demo/Pick.skill", Edited(kPick, "import common.*;", "import common;")}}, Code::LR107,
            "write `import common.*;`", "demo/Pick.skill", kPick);
}

TEST(Fix, LR107ImportOfAnInterface) {
  ExpectFix({{"demo/Turn.action", Edited(kTurn, "import robot.Robot;", "import robot.Robot.Arm;")}},
            Code::LR107, "write `import robot.Robot;`", "demo/Turn.action", kTurn);
}

TEST(Fix, LR108RemovesTheWholeLine) {
  const std::string text =
      Edited(kPick, "import common.*;", "import common.*;\nimport robot.Robot;");
  ExpectFix({{"demo/Pick.skill", text}}, Code::LR108, "remove the import of `robot.Robot`",
            "demo/Pick.skill", kPick);
}

TEST(Fix, LR108RemovingTheOnlyImportLeavesOneBlankLine) {
  const std::string clean = Edited(
      Edited(Edited(kPick, "import common.*;\n\n", ""), "Move approach;", "common.Move approach;"),
      "Grip grip;", "common.Grip grip;");
  const std::string text = Edited(clean, "package demo;\n", "package demo;\n\nimport common.*;\n");
  ExpectFix({{"demo/Pick.skill", text}}, Code::LR108, "remove the import of `common.*`",
            "demo/Pick.skill", clean);
}

TEST(Fix, LR108TrailingCommentGoesWithTheLine) {
  const std::string text =
      Edited(kPick, "import common.*;", "import common.*;\nimport robot.Robot;  // not needed");
  ExpectFix({{"demo/Pick.skill", text}}, Code::LR108, "remove the import of `robot.Robot`",
            "demo/Pick.skill", kPick);
}

TEST(Fix, LR102JoinsTwoExitsOfOneOutcome) {
  const std::string text = Edited(kTurn, "  exit done: arm.torque() >= 1 Nm;\n",
                                  "  exit done: arm.torque() >= 1 Nm;  // firm\n"
                                  "  exit done: arm.torque() < 0 Nm;\n");
  ExpectFix({{"demo/Turn.action", text}}, Code::LR102,
            "join the conditions: `… || arm.torque() < 0 Nm`", "demo/Turn.action",
            Edited(kTurn, "  exit done: arm.torque() >= 1 Nm;\n",
                   "  exit done: arm.torque() >= 1 Nm || arm.torque() < 0 Nm;  // firm\n"));
}

TEST(Fix, LR102ExitsWithARuleBetweenHaveNoFix) {
  // Joining would try the second condition before `slipped`: that is for the user to decide.
  const std::string text = Edited(kTurn, "  exit done: arm.torque() >= 1 Nm;\n",
                                  "  exit done: arm.torque() >= 1 Nm;\n"
                                  "  exit slipped: arm.torque() < 0.5 Nm;\n"
                                  "  exit done: arm.torque() < 0 Nm;\n");
  const auto run = CheckModels(InMemory({{"demo/Turn.action", text}}));
  const Diagnostic* d = FindCode(run->diagnostics, Code::LR102);
  ASSERT_NE(d, nullptr);
  EXPECT_FALSE(d->fix.has_value());
}

// --- Nets ----------------------------------------------------------------------------------------

TEST(Fix, LR104SourceNodeDidYouMean) {
  ExpectFix({{"demo/Pick.skill", Edited(kPick, "  approach -> grip;", "  approahc -> grip;")}},
            Code::LR104, "replace `approahc` with `approach`", "demo/Pick.skill", kPick);
}

TEST(Fix, LR104OutcomeDidYouMean) {
  ExpectFix({{"demo/Pick.skill", Edited(kPick, "grip:empty", "grip:emtpy")}}, Code::LR104,
            "replace `emtpy` with `empty`", "demo/Pick.skill", kPick);
}

TEST(Fix, LR104TargetDidYouMean) {
  ExpectFix({{"demo/Pick.skill", Edited(kPick, "-> missed;", "-> mised;")}}, Code::LR104,
            "replace `mised` with `missed`", "demo/Pick.skill", kPick);
}

TEST(Fix, LR104StartTargetIsANode) {
  // The outcome `picked` is nearer than the node `pick`; a start transition leads to a node.
  const std::string text =
      Edited(Edited(Edited(kPick, "Move approach;", "Move pick;"), "approach (", "pickes ("),
             "approach -> grip", "pick -> grip");
  ExpectFix({{"demo/Pick.skill", text}}, Code::LR104, "replace `pickes` with `pick`",
            "demo/Pick.skill", Edited(text, "pickes (", "pick ("));
}

TEST(Fix, LR105ParameterDidYouMean) {
  ExpectFix({{"demo/Turn.action", Edited(kTurn, "arm.spin(angle,", "arm.spin(angel,")}},
            Code::LR105, "replace `angel` with `angle`", "demo/Turn.action", kTurn);
}

TEST(Fix, LR106MethodDidYouMean) {
  ExpectFix({{"demo/Turn.action", Edited(kTurn, "arm.torque()", "arm.torqeu()")}}, Code::LR106,
            "replace `torqeu` with `torque`", "demo/Turn.action", kTurn);
}

TEST(Fix, LR106MethodDidYouMeanOnlyAmongFittingArities) {
  // `torqu(1)` is near `torque`, which takes no argument: the help says so, and there is no fix.
  const auto run = CheckModels(InMemory(
      {{"demo/Turn.action", Edited(kTurn, "arm.torque() >= 1 Nm", "arm.torqu(1) >= 1 Nm")}}));
  const Diagnostic* d = FindCode(run->diagnostics, Code::LR106);
  ASSERT_NE(d, nullptr);
  EXPECT_FALSE(d->fix.has_value());
  EXPECT_EQ(d->help.value_or(""), "did you mean `torque`? It takes 0 arguments");
}

TEST(Fix, LR106MethodWithoutParentheses) {
  ExpectFix({{"demo/Turn.action", Edited(kTurn, "arm.torque()", "arm.torque")}}, Code::LR106,
            "call it: `torque()`", "demo/Turn.action", kTurn);
}

TEST(Fix, LR106MisspeltMethodWithoutParentheses) {
  ExpectFix({{"demo/Turn.action", Edited(kTurn, "arm.torque()", "arm.torqeu")}}, Code::LR106,
            "replace `torqeu` with `torque()`", "demo/Turn.action", kTurn);
}

TEST(Fix, LR304ParameterDidYouMean) {
  const std::string text = Edited(kPick, "(target = @above)", "(target = @above, sped = 1 m/s)");
  ExpectFix({{"demo/Pick.skill", Edited(text, "sped", "speeed")}}, Code::LR304,
            "replace `speeed` with `speed`", "demo/Pick.skill", Edited(text, "sped", "speed"));
}

TEST(Fix, LR304RemovesAnAssignmentWithoutNearName) {
  ExpectFix({{"demo/Pick.skill",
              Edited(kPick, "(target = @above)", "(target = @above, colour = \"red\")")}},
            Code::LR304, "remove the assignment to `colour`", "demo/Pick.skill", kPick);
}

TEST(Fix, LR304RemovesTheFirstAssignmentWithItsComma) {
  ExpectFix({{"demo/Pick.skill",
              Edited(kPick, "(target = @above)", "(colour = \"red\", target = @above)")}},
            Code::LR304, "remove the assignment to `colour`", "demo/Pick.skill", kPick);
}

TEST(Fix, LR304RemovesTheParenthesesOnATransitionToAnOutcome) {
  ExpectFix({{"demo/Pick.skill", Edited(kPick, "-> missed;", "-> missed (force = 2 N);")}},
            Code::LR304, "remove the assignment to `force`", "demo/Pick.skill", kPick);
}

TEST(Fix, LR307RemovesTheSecondAssignment) {
  ExpectFix({{"demo/Pick.skill",
              Edited(kPick, "(target = @above)", "(target = @above, target = @below)")}},
            Code::LR307, "remove the second assignment to `target`", "demo/Pick.skill", kPick);
}

TEST(Fix, LR303HasNoFix) {
  // The help's value is an example (`@somePose`), not the one the model needs.
  const auto run =
      CheckModels(InMemory({{"demo/Pick.skill", Edited(kPick, " (target = @above)", "")}}));
  const Diagnostic* d = FindCode(run->diagnostics, Code::LR303);
  ASSERT_NE(d, nullptr);
  EXPECT_FALSE(d->fix.has_value());
}

TEST(Fix, LR404AddsATransitionToTheFailureOutcome) {
  const std::string text = Edited(kPick, "  grip:empty -> missed;\n", "");
  ExpectFix({{"demo/Pick.skill", text}}, Code::LR404, "add the transition `grip:empty -> missed;`",
            "demo/Pick.skill", kPick);
}

TEST(Fix, LR404PrefersTheOutcomeOfTheSameName) {
  const std::string text =
      Edited(Edited(kPick, "outcomes picked, missed;", "outcomes picked, empty, failed;"),
             "  grip:empty -> missed;\n", "");
  ExpectFix({{"demo/Pick.skill", text}}, Code::LR404, "add the transition `grip:empty -> empty;`",
            "demo/Pick.skill",
            Edited(text, "  grip:closed -> picked;\n",
                   "  grip:closed -> picked;\n  grip:empty -> empty;\n"));
}

TEST(Fix, LR404InsertsBeforeABraceOnTheSameLine) {
  const std::string text = Edited(kPick, "  grip:closed -> picked;\n  grip:empty -> missed;\n}",
                                  "  grip:closed -> picked; }");
  ExpectFix({{"demo/Pick.skill", text}}, Code::LR404, "add the transition `grip:empty -> missed;`",
            "demo/Pick.skill", Edited(text, "picked; }", "picked; grip:empty -> missed; }"));
}

TEST(Fix, LR404WithoutAFittingOutcomeHasNoFix) {
  // A net that can only succeed: mapping `empty` to `picked` would hide the failure.
  const std::string text = Edited(Edited(kPick, "outcomes picked, missed;", "outcomes picked;"),
                                  "  grip:empty -> missed;\n", "");
  const auto run = CheckModels(InMemory({{"demo/Pick.skill", text}}));
  const Diagnostic* d = FindCode(run->diagnostics, Code::LR404);
  ASSERT_NE(d, nullptr);
  EXPECT_FALSE(d->fix.has_value());
  EXPECT_EQ(d->help.value_or(""),
            "add a transition for `grip:empty`: to a node that recovers, or to a new outcome of "
            "skill `Pick`");
}

TEST(Fix, LR406AddsTheStartTransition) {
  const std::string text = Edited(Edited(kPick, "  start -> approach (target = @above);\n", ""),
                                  "Move approach;", "Open approach;");
  ExpectFix({{"demo/Pick.skill", text}}, Code::LR406, "add `start -> approach;`", "demo/Pick.skill",
            Edited(text, "  approach -> grip;", "  start -> approach;\n  approach -> grip;"));
}

TEST(Fix, LR406NoFixWhenTheFirstNodeNeedsParameters) {
  const auto run = CheckModels(InMemory(
      {{"demo/Pick.skill", Edited(kPick, "  start -> approach (target = @above);\n", "")}}));
  const Diagnostic* d = FindCode(run->diagnostics, Code::LR406);
  ASSERT_NE(d, nullptr);
  EXPECT_FALSE(d->fix.has_value());
  EXPECT_EQ(d->help.value_or(""), "add a `start` transition to `approach` that assigns `target`");
}

TEST(Fix, LR408NamesTheOutcomeNoOtherTransitionTakes) {
  ExpectFix({{"demo/Pick.skill", Edited(kPick, "grip:closed ->", "grip ->")}}, Code::LR408,
            "write `grip:closed`", "demo/Pick.skill", kPick);
  ExpectFix({{"demo/Pick.skill", Edited(kPick, "grip:empty ->", "grip ->")}}, Code::LR408,
            "write `grip:empty`", "demo/Pick.skill", kPick);
}

TEST(Fix, LR408HandlesTheOtherOutcomesToo) {
  const std::string text = Edited(kPick, "  grip:closed -> picked;\n  grip:empty -> missed;\n",
                                  "  grip -> picked;  // done\n");
  ExpectFix({{"demo/Pick.skill", text}}, Code::LR408,
            "write `grip:closed` and add `grip:empty -> missed;`", "demo/Pick.skill",
            Edited(text, "  grip -> picked;  // done\n",
                   "  grip:closed -> picked;  // done\n  grip:empty -> missed;\n"));
}

// --- Workcells and poses -------------------------------------------------------------------------

const std::string kCell =
    "package demo;\n"
    "\n"
    "import robot.Robot;\n"
    "\n"
    "workcell Cell {\n"
    "  robot arm urdf \"arm.urdf\" base (0 m, 0 m, 0 m);\n"
    "  tool gripper urdf \"gripper.urdf\" mount link_ee tcp (0 m, 0 m, 0.1 m);\n"
    "  box table size (1 m, 1 m, 0.1 m) at (0 m, 0 m, -0.05 m);\n"
    "\n"
    "  pose home joints (0 deg, 0 deg, 0 deg);\n"
    "  pose above at (0.4 m, 0 m, 0.3 m) rpy (180 deg, 0 deg, 0 deg);\n"
    "\n"
    "  contact gripper with table;\n"
    "  bind Arm -> arm;\n"
    "  bind Gripper -> gripper;\n"
    "}\n";

TEST(Fix, WorkcellIsClean) {
  const auto run = CheckModels(
      InMemory({{"demo/Cell.workcell", kCell}, {"demo/Pick.skill", kPick}}, "demo/Cell.workcell"));
  for (const Diagnostic& d : run->diagnostics) ADD_FAILURE() << Describe(d);
}

TEST(Fix, LR109PoseDidYouMean) {
  ExpectFix({{"demo/Cell.workcell", kCell}, {"demo/Pick.skill", Edited(kPick, "@above", "@abvoe")}},
            Code::LR109, "replace `@abvoe` with `@above`", "demo/Pick.skill", kPick, "",
            "demo/Cell.workcell");
}

TEST(Fix, LR105WorkcellBodyDidYouMean) {
  ExpectFix({{"demo/Cell.workcell", Edited(kCell, "with table;", "with tabel;")},
             {"demo/Pick.skill", kPick}},
            Code::LR105, "replace `tabel` with `table`", "demo/Cell.workcell", kCell, "",
            "demo/Cell.workcell");
}

TEST(Fix, LR609DeviceDidYouMean) {
  ExpectFix({{"demo/Cell.workcell", Edited(kCell, "-> gripper;", "-> griper;")},
             {"demo/Pick.skill", kPick}},
            Code::LR609, "replace `griper` with `gripper`", "demo/Cell.workcell", kCell, "",
            "demo/Cell.workcell");
}

// --- Reports -------------------------------------------------------------------------------------

TEST(Fix, SarifCarriesTheFix) {
  const Models models = InMemory({{"demo/Turn.action", Edited(kTurn, "2 Nm)", "2 Nmm)")}});
  const auto run = CheckModels(models);
  const auto sarif = nlohmann::json::parse(RenderSarif(run->diagnostics, run->models.sources, {}));
  const auto& result = sarif["runs"][0]["results"][0];
  ASSERT_EQ(result["ruleId"], "LR004");
  ASSERT_TRUE(result.contains("fixes")) << result.dump(2);
  const auto& fix = result["fixes"][0];
  EXPECT_EQ(fix["description"]["text"], "replace `Nmm` with `Nm`");
  const auto& change = fix["artifactChanges"][0];
  EXPECT_EQ(change["artifactLocation"]["uri"],
            result["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]);
  const auto& replacement = change["replacements"][0];
  EXPECT_EQ(replacement["insertedContent"]["text"], "Nm");
  const auto& region = replacement["deletedRegion"];
  EXPECT_EQ(region["startLine"], 11);
  EXPECT_EQ(region["startColumn"], 23);
  EXPECT_EQ(region["endColumn"], 26);
  EXPECT_EQ(region["byteLength"], 3);
  EXPECT_EQ(kTurn.substr(region["byteOffset"].get<std::size_t>(), 2), "Nm");
}

// ---------------------------------------------------------------------------------------------
// Sweeps: every fix the checker proposes, applied one at a time.

struct Tally {
  std::map<std::string, std::pair<std::size_t, std::size_t>> by_code;  // code → applied, held
  std::vector<std::string> failures;
  std::size_t applied = 0, held = 0;

  void Add(const Diagnostic& d, const Applied& result, const std::string& where) {
    ++applied;
    auto& [code_applied, code_held] = by_code[std::string(Info(d.code).name)];
    ++code_applied;
    if (result.gone && result.new_errors.empty()) {
      ++held;
      ++code_held;
      return;
    }
    std::string failure = where + ": " + Describe(d) + " (fix `" + d.fix->title + "`): ";
    if (!result.gone) failure += "still there; ";
    for (const std::string& e : result.new_errors) failure += "new " + e + "; ";
    failures.push_back(failure);
  }

  void Print(const char* what) const {
    std::printf("\n%s: %zu fixes applied, %zu held\n", what, applied, held);
    for (const auto& [code, counts] : by_code) {
      std::printf("  %s %4zu applied %4zu held\n", code.c_str(), counts.first, counts.second);
    }
    for (const std::string& failure : failures)
      std::printf("  did not hold: %s\n", failure.c_str());
  }
};

void ApplyEveryFix(const Models& setup, const std::string& where, Tally& tally) {
  const std::unique_ptr<CheckRun> run = CheckModels(setup);
  for (const Diagnostic& d : run->diagnostics) {
    // A "did you mean `x`?" always carries its edit.
    if (d.help && d.help->starts_with("did you mean `") && d.help->ends_with("`?")) {
      EXPECT_TRUE(d.fix.has_value()) << where << ": " << Describe(d) << " help: " << *d.help;
    }
    if (!d.fix) continue;
    tally.Add(d, ApplyAndCheck(setup, *run, d), where);
  }
}

TEST(FixSweep, GoldenCases) {
  Tally tally;
  for (const std::string& name : golden::CaseNames()) {
    const fs::path dir = kSource / "tests/golden/cases" / name;
    Models setup;
    setup.options = CheckOptionsFor({dir.string()}, {dir.string(), kLibrary.string()});
    // The workcell of a case that checks taught poses (golden.toml `workcell = "…"`).
    const std::string toml = ReadAll(dir / "golden.toml");
    if (const auto at = toml.find("workcell = \""); at != std::string::npos) {
      const auto begin = at + 12;
      setup.options.workcell = (dir / toml.substr(begin, toml.find('"', begin) - begin)).string();
    }
    ApplyEveryFix(setup, name, tally);
  }
  tally.Print("golden cases");
  EXPECT_GT(tally.applied, 10u);
  EXPECT_EQ(tally.held, tally.applied);
}

TEST(FixSweep, FaultyExamples) {
  Tally tally;
  const fs::path models = kSource / "models";
  Models setup;
  setup.options = CheckOptionsFor({(models / "examples/faulty").string()}, {models.string()});
  ApplyEveryFix(setup, "examples/faulty", tally);
  tally.Print("faulty examples");
  EXPECT_EQ(tally.held, tally.applied);
}

// Seeded single mutations of the shipped models, the mistakes a fix can repair.
enum class Mutation { kSwapLetters, kDropLetter, kRemoveImport, kMisspellUnit, kRemoveSemicolon };

struct Mutant {
  Mutation kind;
  fs::path path;
  std::string text;
};

std::vector<Mutant> MakeMutants(const fs::path& library, std::size_t per_kind, unsigned seed) {
  std::vector<std::pair<fs::path, std::string>> files;
  for (const auto& entry : fs::recursive_directory_iterator(library)) {
    if (!IsModelFileName(entry.path().filename().string())) continue;
    if (entry.path().string().find("/examples/faulty/") != std::string::npos) continue;
    files.emplace_back(entry.path(), ReadAll(entry.path()));
  }
  std::sort(files.begin(), files.end());
  std::mt19937 random(seed);
  std::vector<Mutant> mutants;
  for (Mutation kind : {Mutation::kSwapLetters, Mutation::kDropLetter, Mutation::kRemoveImport,
                        Mutation::kMisspellUnit, Mutation::kRemoveSemicolon}) {
    std::size_t made = 0;
    for (int attempt = 0; made < per_kind && attempt < 100000; ++attempt) {
      const auto& [path, text] = files[random() % files.size()];
      const SourceFile source(path.string(), text);
      DiagnosticSink sink;
      Lexer lexer(source, 0, sink);
      std::vector<Token> names, units, imports, semicolons;
      for (Token token = lexer.Next(); token.kind != TokenKind::kEndOfFile; token = lexer.Next()) {
        if (token.kind == TokenKind::kIdentifier && token.text.size() >= 3) names.push_back(token);
        if (token.kind == TokenKind::kQuantityLiteral && token.unit != nullptr)
          units.push_back(token);
        if (token.kind == TokenKind::kImport) imports.push_back(token);
        if (token.kind == TokenKind::kSemicolon) semicolons.push_back(token);
      }
      Mutant mutant{kind, path, text};
      switch (kind) {
        case Mutation::kSwapLetters: {
          if (names.empty()) continue;
          const Token& token = names[random() % names.size()];
          const std::size_t at = token.span.begin + random() % (token.text.size() - 1);
          if (mutant.text[at] == mutant.text[at + 1]) continue;
          std::swap(mutant.text[at], mutant.text[at + 1]);
          break;
        }
        case Mutation::kDropLetter: {
          if (names.empty()) continue;
          const Token& token = names[random() % names.size()];
          if (token.text.size() < 4) continue;
          mutant.text.erase(token.span.begin + random() % token.text.size(), 1);
          break;
        }
        case Mutation::kRemoveImport: {
          if (imports.empty()) continue;
          const std::uint32_t begin = imports[random() % imports.size()].span.begin;
          mutant.text.erase(begin, mutant.text.find(';', begin) + 1 - begin);
          break;
        }
        case Mutation::kMisspellUnit: {
          if (units.empty()) continue;
          const Token& token = units[random() % units.size()];
          const auto end = static_cast<std::size_t>(token.unit_text.data() - source.text().data()) +
                           token.unit_text.size();
          mutant.text.insert(end, 1, token.unit_text.back());  // `mm` → `mmm`, `deg` → `degg`
          break;
        }
        case Mutation::kRemoveSemicolon: {
          if (semicolons.empty()) continue;
          mutant.text.erase(semicolons[random() % semicolons.size()].span.begin, 1);
          break;
        }
      }
      if (mutant.text == text) continue;
      mutants.push_back(std::move(mutant));
      ++made;
    }
  }
  return mutants;
}

TEST(FixSweep, MutatedShippedModels) {
  const fs::path models = kSource / "models";
  Models clean;
  clean.options = CheckOptionsFor({models.string()}, {models.string()});
  clean.options.exclude = {(models / "examples/faulty/**").string()};  // faulty on purpose
  {
    const auto run = CheckModels(clean);
    for (const Diagnostic& d : run->diagnostics) {
      if (d.severity == Severity::kError) ADD_FAILURE() << Describe(d);
    }
    ASSERT_EQ(run->error_count(), 0u) << "the shipped library must be clean";
  }
  Tally tally;
  std::size_t mutants = 0, with_fix = 0;
  for (const Mutant& mutant : MakeMutants(models, 50, 20261218)) {
    Models setup = clean;
    setup.overlays.Set(mutant.path.string(), mutant.text);
    const std::size_t before = tally.applied;
    ApplyEveryFix(setup, fs::relative(mutant.path, models).string(), tally);
    ++mutants;
    if (tally.applied > before) ++with_fix;
  }
  tally.Print("mutated shipped models");
  std::printf("  %zu mutants, %zu with at least one fix\n", mutants, with_fix);
  EXPECT_GT(with_fix, mutants / 2);
  // A misspelt declaration (a parameter, an outcome, a model's name) makes its correct uses the
  // unknown names, and their "did you mean" proposes the misspelling: such a fix removes its
  // finding but not the mistake. They are few; the rest must hold.
  EXPECT_GE(static_cast<double>(tally.held), 0.95 * static_cast<double>(tally.applied));
}

}  // namespace
}  // namespace lr
