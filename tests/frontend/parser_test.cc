#include <gtest/gtest.h>

#include <algorithm>

#include "frontend/ast_dump.h"
#include "tests/frontend/test_util.h"

namespace lr {
namespace {

using testing_util::ParseText;

TEST(Parser, ClassDiagram) {
  auto p = ParseText(R"(package lbr;
<<robot>> classdiagram LBR {
  interface Arm extends Device, other.Base {
    <<ptp>> void moveTo(Pose target, Velocity speed);
    <<sensor>> Torque torque();
  }
  interface Device;
}
)");
  EXPECT_TRUE(p->codes.empty()) << ::testing::PrintToString(p->codes);
  const auto& cd = std::get<ast::ClassDiagram>(p->file.model);
  EXPECT_TRUE(cd.IsRobotApi());
  ASSERT_EQ(cd.interfaces.size(), 2u);
  EXPECT_EQ(cd.interfaces[0].extends[1].ToString(), "other.Base");
  ASSERT_EQ(cd.interfaces[0].methods.size(), 2u);
  EXPECT_TRUE(cd.interfaces[0].methods[0].stereotypes.Has("ptp"));
  EXPECT_EQ(cd.interfaces[0].methods[0].params[1].type.ToString(), "Velocity");
  EXPECT_FALSE(cd.interfaces[1].has_body);
}

TEST(Parser, ActionWithRulesLikelihoodsAndDuration) {
  auto p = ParseText(R"(package a;
import lbr.*;
action Spin {
  parameters {
    Arm arm;
    Angle angle = 360 deg;
  }
  execution {
    arm.spin(angle, 2 Nm, 300 Nm/rad);
  }
  entry: arm.externalForce() < 20 N;
  exit tightened (p = 0.7): arm.torque() >= 2 Nm;
  exit other (p = 0.3): !(arm.rotated() >= angle) || arm.torque() < 2 Nm;
  duration 2 s;
}
)");
  EXPECT_TRUE(p->codes.empty()) << ::testing::PrintToString(p->codes);
  const auto& action = std::get<ast::Action>(p->file.model);
  EXPECT_EQ(action.parameters.parameters.size(), 2u);
  EXPECT_EQ(action.exits.size(), 2u);
  EXPECT_DOUBLE_EQ(*action.exits[0].likelihood, 0.7);
  ASSERT_TRUE(action.duration != nullptr);
  EXPECT_EQ(DumpExpr(*action.exits[1].condition),
            "(|| (! (>= (. arm rotated ()) angle)) (< (. arm torque ()) qty:2_Nm))");
  EXPECT_EQ(DumpExpr(*action.execution[0].expr),
            "(. arm spin ( angle qty:2_Nm qty:300_Nm/rad))");
}

TEST(Parser, NetWithShorthandSourcesAndAssignments) {
  auto p = ParseText(R"(package s;
skill Screwing {
  parameters { Torque torque = 2 Nm; }
  outcomes fixed, failed;
  Spin spin;
  a.b.Open release;
  start -> spin (maxTorque = torque, angle = 90 deg);
  spin:tightened -> fixed;
  spin:pushed, spin:pulled -> failed;
  release -> spin;
}
)");
  EXPECT_TRUE(p->codes.empty()) << ::testing::PrintToString(p->codes);
  const auto& net = std::get<ast::Net>(p->file.model);
  EXPECT_EQ(net.kind, ast::NetKind::kSkill);
  ASSERT_EQ(net.nodes.size(), 2u);
  EXPECT_EQ(net.nodes[1].model.ToString(), "a.b.Open");
  ASSERT_EQ(net.transitions.size(), 4u);
  EXPECT_TRUE(net.transitions[0].from_start);
  EXPECT_EQ(net.transitions[0].assignments.size(), 2u);
  EXPECT_EQ(net.transitions[2].sources.size(), 2u);
  EXPECT_FALSE(net.transitions[3].sources[0].outcome.has_value());
}

// The parser reserves a net's nodes and transitions from a count of `;` and `->` in its text,
// bounded by the text's size: comments full of both, and transitions written shorter than the
// bound assumes, parse to the same tree as the plain net, every transition kept.
TEST(Parser, NetVectorsReservedFromTheTextGiveTheSameTree) {
  std::string plain = "package demo;\nskill S {\n  outcomes ok;\n  A a;\n  B b;\n  start -> a;\n";
  std::string terse = plain;
  for (int i = 0; i < 300; ++i) {
    plain += "  a:x" + std::to_string(i) + " -> b;\n";
    terse += "a:x" + std::to_string(i) + "->b;";
  }
  plain += "  b -> ok (p = 1, q = 2, r = 3);\n}\n";
  terse += "b->ok(p=1,q=2,r=3);}";
  // The comments lie inside the net, where the counting starts.
  std::string noisy = plain;
  noisy.insert(noisy.find("  A a;"),
               "  // -> -> ; ; -> ;\n  /* " + std::string(500, ';') + " -> */\n");
  auto without_comments = [](const std::string& dump) {
    std::string kept;
    for (std::size_t begin = 0; begin < dump.size();) {
      const std::size_t end = std::min(dump.find('\n', begin), dump.size());
      if (dump.compare(begin, 8, "comment ") != 0) kept += dump.substr(begin, end + 1 - begin);
      begin = end + 1;
    }
    return kept;
  };
  auto a = ParseText(plain);
  auto b = ParseText(terse);
  auto c = ParseText(noisy);
  EXPECT_TRUE(a->codes.empty()) << ::testing::PrintToString(a->codes);
  EXPECT_TRUE(b->codes.empty()) << ::testing::PrintToString(b->codes);
  EXPECT_TRUE(c->codes.empty()) << ::testing::PrintToString(c->codes);
  const auto& net = std::get<ast::Net>(a->file.model);
  ASSERT_EQ(net.transitions.size(), 302u);
  ASSERT_EQ(net.transitions.back().assignments.size(), 3u);
  EXPECT_EQ(net.transitions.back().assignments[2].parameter.name, "r");
  EXPECT_EQ(DumpAst(a->file), DumpAst(b->file));
  EXPECT_EQ(DumpAst(a->file), without_comments(DumpAst(c->file)));
  EXPECT_EQ(c->file.comments.size(), 2u);
}

// The assignments of one transition never leak into the next, also when a transition's
// assignments break off at a syntax error.
TEST(Parser, AssignmentsBelongToTheirTransition) {
  auto p = ParseText(R"(package demo;
skill S {
  outcomes ok;
  A a;
  B b;
  start -> a (x = 1, y = 2);
  a:one -> b (z = 3, = 4);
  a:two -> b (w = 5);
  b -> ok;
}
)");
  EXPECT_EQ(p->codes, (std::vector<std::string>{"LR003@7:22"}));
  const auto& net = std::get<ast::Net>(p->file.model);
  ASSERT_EQ(net.transitions.size(), 3u);  // the broken one is dropped
  ASSERT_EQ(net.transitions[0].assignments.size(), 2u);
  EXPECT_EQ(net.transitions[0].assignments[1].parameter.name, "y");
  ASSERT_EQ(net.transitions[1].assignments.size(), 1u);
  EXPECT_EQ(net.transitions[1].assignments[0].parameter.name, "w");
  EXPECT_TRUE(net.transitions[2].assignments.empty());
}

TEST(Parser, Workcell) {
  auto p = ParseText(R"(package cells;
workcell ScrewCell {
  robot lbr urdf "../robots/iiwa14.urdf" base (0 m, 0 m, 0.9 m) rpy (0 deg, 0 deg, 0 deg);
  tool gripper urdf "../robots/g.urdf" mount iiwa_link_ee tcp (0 m, 0 m, 0.16 m);
  box table size (1.2 m, 0.8 m, 0.04 m) at (0.6 m, 0 m, 0.88 m);
  cylinder post radius 30 mm length 0.3 m at (0.5 m, -0.3 m, 1.05 m);
  object cylinder screw radius 4 mm length 25 mm at (0.55 m, 0.25 m, 0.9125 m);
  mesh fixture file "f.stl" scale 0.001 at (0 m, 0 m, 0 m) rpy (0 deg, 0 deg, 90 deg);
  contact screw with post;
  pose home joints (0 deg, 30 deg, 0 deg, -60 deg, 0 deg, 90 deg, 0 deg);
  pose aboveScrew at (0.55 m, 0.25 m, 1.1 m) rpy (180 deg, 0 deg, 0 deg);
  bind Arm -> lbr;
}
)");
  EXPECT_TRUE(p->codes.empty()) << ::testing::PrintToString(p->codes);
  const auto& cell = std::get<ast::Workcell>(p->file.model);
  ASSERT_EQ(cell.items.size(), 10u);
  const auto& screw = std::get<ast::ShapeItem>(cell.items[4].item);
  EXPECT_TRUE(screw.movable);
  EXPECT_EQ(screw.kind, ast::ShapeKind::kCylinder);
  const auto& home = std::get<ast::PoseItem>(cell.items[7].item);
  EXPECT_TRUE(home.is_joint_pose);
  EXPECT_EQ(home.joints.size(), 7u);
}

TEST(Parser, WorkcellRobotPackageItems) {
  auto p = ParseText(R"(package cells;
workcell PandaCell {
  robot panda urdf "panda.urdf" srdf "panda.srdf" tip panda_link8 base (0 m, 0 m, 0 m);
  tool hand urdf "hand.urdf" mount "panda_link8" at (0 m, 0 m, 0.1 m) rpy (0 deg, 0 deg, -45 deg) tcp (0 m, 0 m, 0.2 m) open (40 mm, 40 mm) suction;
  allow panda_link0 with "table";
  pose pick at (0.5 m, 0 m, 0.3 m) rpy (180 deg, 0 deg, 0 deg) near (0 deg, 0 deg, 0 deg, -90 deg, 0 deg, 90 deg, 45 deg);
}
)");
  EXPECT_TRUE(p->codes.empty()) << ::testing::PrintToString(p->codes);
  const auto& cell = std::get<ast::Workcell>(p->file.model);
  ASSERT_EQ(cell.items.size(), 4u);
  const auto& robot = std::get<ast::RobotItem>(cell.items[0].item);
  ASSERT_TRUE(robot.srdf && robot.tip);
  EXPECT_EQ(robot.srdf->value, "panda.srdf");
  EXPECT_EQ(robot.tip->name.name, "panda_link8");
  const auto& tool = std::get<ast::ToolItem>(cell.items[1].item);
  EXPECT_TRUE(tool.mount_is_string);
  EXPECT_TRUE(tool.mount_at && tool.mount_rpy);
  EXPECT_EQ(tool.open.size(), 2u);
  EXPECT_TRUE(tool.suction);
  const auto& allow = std::get<ast::AllowItem>(cell.items[2].item);
  EXPECT_EQ(allow.first.name.name, "panda_link0");
  EXPECT_TRUE(allow.second.is_string);
  const auto& pick = std::get<ast::PoseItem>(cell.items[3].item);
  EXPECT_EQ(pick.near.size(), 7u);
}

TEST(Parser, ReportsEveryErrorOfAFile) {
  auto p = ParseText(R"(package s;
skill Bad {
  outcomes ok;
  Spin spin
  Open open;
  start -> spin (x = );
  spin:done ok;
  open -> ok;
  -> ok;
}
)");
  const std::vector<std::string> expected = {"LR003@4:12", "LR003@6:22", "LR003@7:13",
                                             "LR003@9:3"};
  EXPECT_EQ(p->codes, expected);
  // Recovery kept the good items.
  const auto& net = std::get<ast::Net>(p->file.model);
  EXPECT_EQ(net.nodes.size(), 2u);
  EXPECT_EQ(net.transitions.size(), 1u);
}

TEST(Parser, MissingSemicolonAtLineEndIsAssumed) {
  auto p = ParseText("package a;\nskill S {\n  outcomes ok\n  A a;\n  start -> a;\n  a -> ok;\n}\n");
  EXPECT_EQ(p->codes, std::vector<std::string>{"LR003@3:14"});
  EXPECT_EQ(std::get<ast::Net>(p->file.model).nodes.size(), 1u);
}

TEST(Parser, ExpectedFoundMessage) {
  auto p = ParseText("package a;\nskill S {\n  outcomes ok;\n  start => a;\n}\n");
  ASSERT_FALSE(p->diagnostics.empty());
  EXPECT_EQ(p->diagnostics[0].message, "expected `->` in the transition, found `=`");
}

std::string Nested(std::size_t depth) {
  return "package a;\naction A {\n  execution {\n    arm.spin(" + std::string(depth, '(') + "1" +
         std::string(depth, ')') + ");\n  }\n  exit done: true;\n}\n";
}

TEST(Parser, DeepNestingIsACleanLR003) {
  auto p = ParseText(Nested(100000));
  ASSERT_EQ(p->diagnostics.size(), 1u) << ::testing::PrintToString(p->codes);
  EXPECT_EQ(p->diagnostics[0].code, Code::LR003);
  EXPECT_NE(p->diagnostics[0].message.find("nesting too deep"), std::string::npos);
  // The rest of the action still parsed.
  EXPECT_EQ(std::get<ast::Action>(p->file.model).exits.size(), 1u);
}

TEST(Parser, NestingWithinTheLimitParses) {
  auto p = ParseText(Nested(100));
  EXPECT_TRUE(p->codes.empty()) << ::testing::PrintToString(p->codes);
}

TEST(Parser, LongOperatorChainsAndUnaryRunsAreBounded) {
  std::string sum = "1";
  for (int i = 0; i < 100000; ++i) sum += " + 1";
  auto p = ParseText("package a;\nskill S {\n  outcomes ok;\n  A a;\n  start -> a (x = " + sum +
                     ");\n  a -> ok;\n}\n");
  ASSERT_FALSE(p->diagnostics.empty());
  EXPECT_EQ(p->diagnostics[0].code, Code::LR003);
  auto q = ParseText("package a;\naction A {\n  execution { a.b(); }\n  exit x: " +
                     std::string(100000, '!') + "true;\n}\n");
  ASSERT_EQ(q->diagnostics.size(), 1u);
  EXPECT_EQ(q->diagnostics[0].code, Code::LR003);
}

TEST(Parser, ComparisonsDoNotChain) {
  auto p = ParseText("package a;\naction A {\n  execution { a.b(); }\n  exit x: 1 < 2 < 3;\n}\n");
  ASSERT_EQ(p->diagnostics.size(), 1u);
  EXPECT_EQ(p->diagnostics[0].code, Code::LR003);
  ASSERT_TRUE(p->diagnostics[0].help.has_value());
}

TEST(Parser, ActionSectionOrderIsEnforced) {
  auto p = ParseText(
      "package a;\naction A {\n  exit x: true;\n  execution { a.b(); }\n}\n");
  EXPECT_EQ(p->codes, std::vector<std::string>{"LR003@4:3"});
}

TEST(Parser, TrailingContentAfterTheModel) {
  auto p = ParseText("package a;\nskill S {\n  outcomes ok;\n}\nskill T {}\n");
  EXPECT_EQ(p->codes, std::vector<std::string>{"LR003@5:1"});
}

TEST(Parser, EmptyFileIsOneError) {
  auto p = ParseText("");
  ASSERT_EQ(p->diagnostics.size(), 1u);
  EXPECT_EQ(p->diagnostics[0].code, Code::LR003);
  EXPECT_FALSE(p->file.has_model());
}

TEST(Parser, SpansCoverTheirNodes) {
  const std::string text = "package a;\nskill S {\n  outcomes ok;\n  A a;\n  start -> a;\n  a -> ok;\n}\n";
  auto p = ParseText(text);
  const auto& net = std::get<ast::Net>(p->file.model);
  const Span node = net.nodes[0].span;
  EXPECT_EQ(text.substr(node.begin, node.end - node.begin), "A a;");
  const Span t = net.transitions[1].span;
  EXPECT_EQ(text.substr(t.begin, t.end - t.begin), "a -> ok;");
}

}  // namespace
}  // namespace lr

namespace lr {
namespace {

using testing_util::LexAll;
using testing_util::ParseText;

// One mistake, one finding: a missing brace is reported where it is missing, and the rest of
// the file parses as written.
TEST(BraceRecovery, MissingCloseBeforeASectionIsOneFindingAndTheNetParses) {
  auto p = ParseText(R"(package a;
skill S {
  parameters {
    Pose target;
  outcomes done, failed;
  MoveTo go;
  start -> go (target = target);
  go -> done;
}
)");
  ASSERT_EQ(p->codes, std::vector<std::string>{"LR003@4:17"}) << p->diagnostics[0].message;
  EXPECT_EQ(p->diagnostics[0].message,
            "expected `}` to close `parameters` before keyword `outcomes`");
  ASSERT_EQ(p->diagnostics[0].notes.size(), 1u);
  EXPECT_EQ(p->diagnostics[0].notes[0].message, "this `{` is never closed");
  const auto& net = std::get<ast::Net>(p->file.model);
  EXPECT_EQ(net.parameters.parameters.size(), 1u);
  EXPECT_EQ(net.outcomes.size(), 2u);
  EXPECT_EQ(net.nodes.size(), 1u);
  EXPECT_EQ(net.transitions.size(), 2u);
}

TEST(BraceRecovery, MissingCloseIsFoundByIndentationWhereNoKeywordTellsIt) {
  auto p = ParseText(R"(package a;
classdiagram D {
  interface Arm {
    void moveTo(Pose target);
  interface Gripper {
    void open();
  }
}
)");
  ASSERT_EQ(p->codes, std::vector<std::string>{"LR003@4:30"});
  const auto& cd = std::get<ast::ClassDiagram>(p->file.model);
  ASSERT_EQ(cd.interfaces.size(), 2u);
  EXPECT_EQ(cd.interfaces[0].methods.size(), 1u);
  EXPECT_EQ(cd.interfaces[1].methods.size(), 1u);
}

TEST(BraceRecovery, MissingOpenIsAssumedAndTheBlockParses) {
  auto p = ParseText(R"(package a;
action A
  parameters
    Arm arm;
  }
  execution {
    arm.stop();
  }
  exit done: true;
}
)");
  ASSERT_EQ(p->codes, (std::vector<std::string>{"LR003@2:9", "LR003@3:13"}));
  EXPECT_EQ(p->diagnostics[0].message,
            "expected `{` to open action `A`, found keyword `parameters`");
  const auto& action = std::get<ast::Action>(p->file.model);
  EXPECT_EQ(action.parameters.parameters.size(), 1u);
  EXPECT_EQ(action.execution.size(), 1u);
  EXPECT_EQ(action.exits.size(), 1u);
}

TEST(BraceRecovery, UnclosedBlocksAtTheEndAreOneFinding) {
  auto p = ParseText(R"(package a;
action A {
  execution {
    arm.stop();
)");
  ASSERT_EQ(p->codes, std::vector<std::string>{"LR003@4:16"});
  EXPECT_EQ(p->diagnostics[0].message, "expected `}` to close `execution`, found end of file");
}

TEST(BraceRecovery, FlatLayoutIsNeverMistakenForAMissingBrace) {
  auto p = ParseText(R"(package a;
skill S {
parameters {
Pose target;
}
outcomes done;
MoveTo go;
start -> go;
go -> done;
}
)");
  EXPECT_TRUE(p->codes.empty()) << ::testing::PrintToString(p->codes);
}

TEST(UnitSpelling, CommonSpellingsSuggestTheUnit) {
  std::vector<Diagnostic> diagnostics;
  LexAll("200 mm/sec 1 m/sec 3 sec 90 degrees", &diagnostics);
  std::vector<std::string> helps;
  for (const Diagnostic& d : diagnostics) helps.push_back(d.help.value_or(""));
  EXPECT_EQ(helps, (std::vector<std::string>{"did you mean `mm/s`?", "did you mean `m/s`?",
                                             "did you mean `s`?", "did you mean `deg`?"}));
  // A unit divided by a name stays a division.
  diagnostics.clear();
  const std::vector<Token> tokens = LexAll("5 mm/t", &diagnostics);
  EXPECT_TRUE(diagnostics.empty());
  ASSERT_EQ(tokens.size(), 3u);
  EXPECT_EQ(tokens[0].unit_text, "mm");
}

}  // namespace
}  // namespace lr

namespace lr {
namespace {

TEST(EditDistance, SwappedNeighboursAreOneEdit) {
  EXPECT_EQ(EditDistance("doen", "done"), 1u);
  EXPECT_EQ(EditDistance("traget", "target"), 1u);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(EditDistance("", "abc"), 3u);
  EXPECT_EQ(EditDistance("abc", "abc"), 0u);
  EXPECT_EQ(EditDistance("ca", "abc"), 3u);  // optimal string alignment: no edit of a swap
}

}  // namespace
}  // namespace lr
