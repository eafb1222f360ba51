// Name resolution, types and units, parameter propagation: behaviour beyond the golden codes
// (messages name the types with their units; help texts carry the fix).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pipeline/check.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

const fs::path kLibrary = fs::path(LR_SOURCE_DIR) / "tests/golden/lib";

std::vector<Diagnostic> Check(const std::string& name, const std::string& relative,
                              const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("lr-resolve-" + name);
  fs::remove_all(dir);
  fs::create_directories((dir / relative).parent_path());
  std::ofstream(dir / relative, std::ios::binary) << text;
  auto run = RunCheck(CheckOptionsFor({dir.string()}, {dir.string(), kLibrary.string()}, {}));
  fs::remove_all(dir);
  return run->diagnostics;
}

const Diagnostic* Find(const std::vector<Diagnostic>& ds, Code code) {
  for (const Diagnostic& d : ds) {
    if (d.code == code) return &d;
  }
  return nullptr;
}

TEST(Types, AddingLengthToAngleNamesBothDimensions) {
  auto ds = Check("dim", "demo/S.skill",
                  "package demo;\nimport common.*;\nskill S {\n  outcomes ok;\n  Move m;\n"
                  "  start -> m (target = @p, speed = 2 m + 90 deg);\n  m -> ok;\n}\n");
  const Diagnostic* d = Find(ds, Code::LR302);
  ASSERT_NE(d, nullptr);
  EXPECT_NE(d->message.find("`Length` (m)"), std::string::npos) << d->message;
  EXPECT_NE(d->message.find("`Angle` (rad)"), std::string::npos) << d->message;
}

TEST(Types, ForceTimesLengthIsATorque) {
  auto ds = Check("torque", "demo/T.action",
                  "package demo;\nimport robot.Robot;\naction T {\n  parameters {\n    Arm arm;\n  }\n"
                  "  execution {\n    arm.spin(90 deg, 10 N * 0.2 m);\n  }\n"
                  "  exit done: arm.torque() >= 2 N * 1 m;\n}\n");
  EXPECT_TRUE(ds.empty()) << ds[0].message;
}

TEST(Types, WrongArgumentUnitIsLR305) {
  auto ds = Check("arg", "demo/T.action",
                  "package demo;\nimport robot.Robot;\naction T {\n  parameters {\n    Arm arm;\n  }\n"
                  "  execution {\n    arm.spin(90 deg, 2 N);\n  }\n  exit done: true;\n}\n");
  const Diagnostic* d = Find(ds, Code::LR305);
  ASSERT_NE(d, nullptr);
  EXPECT_NE(d->message.find("`Torque` (N·m)"), std::string::npos) << d->message;
  EXPECT_NE(d->message.find("`Force` (N)"), std::string::npos) << d->message;
}

TEST(Types, BareNumberIsAQuantityOnlyWhenZero) {
  auto ds = Check("zero", "demo/T.action",
                  "package demo;\nimport robot.Robot;\naction T {\n  parameters {\n    Arm arm;\n  }\n"
                  "  execution {\n    arm.spin(0, 2);\n  }\n  exit done: arm.torque() > 0;\n}\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].code, Code::LR305);
  ASSERT_TRUE(ds[0].help.has_value());
  EXPECT_NE(ds[0].help->find("`Nm`"), std::string::npos);
}

TEST(Types, ConditionMustBeBoolean) {
  auto ds = Check("cond", "demo/T.action",
                  "package demo;\nimport robot.Robot;\naction T {\n  parameters {\n    Arm arm;\n  }\n"
                  "  execution {\n    arm.spin(1 rad, 2 Nm);\n  }\n  exit done: arm.torque();\n}\n");
  const Diagnostic* d = Find(ds, Code::LR306);
  ASSERT_NE(d, nullptr);
  EXPECT_NE(d->message.find("`Torque`"), std::string::npos);
}

TEST(Layers, RulesMayOnlyQuerySensors) {
  auto ds = Check("rule", "demo/T.action",
                  "package demo;\nimport robot.Robot;\naction T {\n  parameters {\n    Arm arm;\n"
                  "    Pose p;\n  }\n  execution {\n    arm.spin(1 rad, 2 Nm);\n  }\n"
                  "  entry: arm.reached(p);\n  exit done: arm.moveTo(p, 1 m/s) == arm.moveTo(p, 1 m/s);\n}\n");
  EXPECT_NE(Find(ds, Code::LR208), nullptr);
}

TEST(Layers, ExecutionCallsExactlyOneRobotMethod) {
  auto ds = Check("two", "demo/T.action",
                  "package demo;\nimport robot.Robot;\naction T {\n  parameters {\n    Arm arm;\n  }\n"
                  "  execution {\n    arm.spin(1 rad, 2 Nm);\n    arm.spin(1 rad, 2 Nm);\n  }\n"
                  "  exit done: true;\n}\n");
  EXPECT_NE(Find(ds, Code::LR205), nullptr);
}

TEST(Propagation, MissingParameterIsLR303WithHelp) {
  auto ds = Check("prop", "demo/S.skill",
                  "package demo;\nimport common.*;\nskill S {\n  outcomes ok;\n  Move m;\n"
                  "  start -> m;\n  m -> ok;\n}\n");
  const Diagnostic* d = Find(ds, Code::LR303);
  ASSERT_NE(d, nullptr);
  ASSERT_TRUE(d->help.has_value());
  EXPECT_EQ(*d->help, "add `(target = @somePose)` to the transition");
  ASSERT_FALSE(d->notes.empty());
  EXPECT_TRUE(d->notes[0].span.valid());
}

TEST(Propagation, EnclosingParameterOfTheSameNamePropagates) {
  auto ds = Check("prop2", "demo/S.skill",
                  "package demo;\nimport common.*;\nskill S {\n  parameters {\n    Pose target;\n  }\n"
                  "  outcomes ok;\n  Move m;\n  start -> m;\n  m -> ok;\n}\n");
  EXPECT_TRUE(ds.empty()) << ds[0].message;
}

TEST(Propagation, PropagatedTypeMustMatch) {
  auto ds = Check("prop3", "demo/S.skill",
                  "package demo;\nimport common.*;\nskill S {\n  parameters {\n    Length target;\n  }\n"
                  "  outcomes ok;\n  Move m;\n  start -> m;\n  m -> ok;\n}\n");
  EXPECT_NE(Find(ds, Code::LR309), nullptr);
}

TEST(Propagation, AssignmentToUnknownOrTwiceAssignedParameter) {
  auto ds = Check("assign", "demo/S.skill",
                  "package demo;\nimport common.*;\nskill S {\n  outcomes ok;\n  Move m;\n"
                  "  start -> m (target = @a, target = @b, sped = 1 m/s);\n  m -> ok;\n}\n");
  EXPECT_NE(Find(ds, Code::LR304), nullptr);
  EXPECT_NE(Find(ds, Code::LR307), nullptr);
}

TEST(Layers, NodesMustBeOfTheLayerBelow) {
  auto ds = Check("layer", "demo/T.task",
                  "package demo;\nimport common.*;\ntask T {\n  outcomes ok;\n  Move m;\n"
                  "  start -> m (target = @p);\n  m -> ok;\n}\n");
  EXPECT_NE(Find(ds, Code::LR202), nullptr);
}

TEST(Layers, OutcomeOmittedWithSeveralOutcomesIsLR408) {
  auto ds = Check("omit", "demo/S.skill",
                  "package demo;\nimport common.*;\nskill S {\n  outcomes ok;\n  Grip g;\n"
                  "  start -> g;\n  g -> ok;\n}\n");
  EXPECT_NE(Find(ds, Code::LR408), nullptr);
}

}  // namespace
}  // namespace lr

namespace lr {
namespace {

std::vector<Diagnostic> CheckFiles(const std::string& name,
                                   const std::vector<std::pair<std::string, std::string>>& files) {
  const fs::path dir = fs::temp_directory_path() / ("lr-resolve-" + name);
  fs::remove_all(dir);
  for (const auto& [relative, text] : files) {
    fs::create_directories((dir / relative).parent_path());
    std::ofstream(dir / relative, std::ios::binary) << text;
  }
  auto run = RunCheck(CheckOptionsFor({dir.string()}, {dir.string(), kLibrary.string()}, {}));
  fs::remove_all(dir);
  return run->diagnostics;
}

// The errors' codes (a parameter left unused by a typo is also an LR308 warning).
std::vector<std::string> Codes(std::vector<Diagnostic>& ds) {
  std::erase_if(ds, [](const Diagnostic& d) { return d.severity != Severity::kError; });
  std::vector<std::string> codes;
  for (const Diagnostic& d : ds) codes.emplace_back(Info(d.code).name);
  return codes;
}

// One mistake, one finding: a misspelt declaration is reported where it is, and the models that
// use it stay silent about what it seems to lack.
TEST(Poisoning, MisspeltParameterIsOneFindingWhereItIs) {
  auto ds = CheckFiles(
      "misspelt-parameter",
      {{"demo/Go.skill",
        "package demo;\nimport common.*;\nskill Go {\n  parameters {\n    Pose traget;\n  }\n"
        "  outcomes done;\n  Move m;\n  start -> m (target = target);\n  m -> done;\n}\n"},
       {"demo/Fetch.task",
        "package demo;\ntask Fetch {\n  outcomes fetched;\n  Go go;\n"
        "  start -> go (target = @p);\n  go -> fetched;\n}\n"}});
  ASSERT_EQ(Codes(ds), std::vector<std::string>{"LR105"}) << ds[0].message;
  EXPECT_EQ(ds[0].help.value_or(""), "did you mean `traget`?");
}

TEST(Poisoning, NetWithAnErrorIsNotAnalysedAndItsParentsSeeItsOutcomes) {
  auto ds = CheckFiles(
      "net-with-error",
      {{"demo/Go.skill",
        "package demo;\nimport common.*;\nskill Go {\n  outcomes done;\n  Move m;\n"
        "  start -> m (target = @p);\n  m -> doen;\n}\n"},
       {"demo/Fetch.task",
        "package demo;\ntask Fetch {\n  outcomes fetched;\n  Go go;\n"
        "  start -> go;\n  go:done -> fetched;\n}\n"}});
  // No livelock, unhandled or unreachable outcome in `Go` or in `Fetch`: only the typo.
  ASSERT_EQ(Codes(ds), std::vector<std::string>{"LR104"}) << ds[0].message;
  EXPECT_EQ(ds[0].help.value_or(""), "did you mean `done`?");
}

TEST(Poisoning, UnresolvedTypeIsOneFindingNotAnUnassignedParameterInEveryUser) {
  auto ds = CheckFiles(
      "unresolved-type",
      {{"demo/Hold.action",
        "package demo;\nimport robot.Robot;\naction Hold {\n  parameters {\n    Arm arm;\n"
        "    Grippr gripper;\n  }\n  execution {\n    arm.moveTo(@p, 1 m/s);\n  }\n"
        "  exit done: true;\n}\n"},
       {"demo/Keep.skill",
        "package demo;\nskill Keep {\n  outcomes kept;\n  Hold a;\n  Hold b;\n"
        "  start -> a;\n  a -> b;\n  b -> kept;\n}\n"}});
  ASSERT_EQ(Codes(ds), std::vector<std::string>{"LR101"}) << ds[0].message;
  EXPECT_EQ(ds[0].help.value_or(""), "did you mean `Gripper`?");
}

}  // namespace
}  // namespace lr
