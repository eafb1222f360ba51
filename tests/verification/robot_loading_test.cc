// The robot description loader: joints, chains, off-chain joints, SRDF, drake filter groups,
// mesh paths, xacro, LR617, meshes, hostile input, and the published descriptions in
// ../shared/robots (skipped when that folder is absent).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "verification/collision_matrix.h"
#include "verification/internal/mesh.h"
#include "verification/internal/robot_model.h"
#include "tests/missing_tool.h"

namespace lr::verification {
namespace {

namespace fs = std::filesystem;

const fs::path kFixtures = fs::path(LR_SOURCE_DIR) / "tests/verification/robots";
const fs::path kHand = kFixtures / "hand_description";
const fs::path kShared = fs::path(LR_SOURCE_DIR "/../shared/robots");

#define SKIP_WITHOUT_PUBLISHED_ROBOTS()                                              \
  if (!fs::is_directory(kShared))                                                    \
  LR_MISSING_TOOL() << "the published robot descriptions are not at " << kShared.string() \
               << " (../shared/robots beside the checkout)"

// A folder of its own for each test (CTest runs tests in parallel).
fs::path TestDir() {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "-" + info->name();
  for (char& c : name) {
    if (c == '/') c = '-';
  }
  const fs::path dir = fs::temp_directory_path() / ("lr-robot-loading-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

fs::path Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// 1-based line of the first occurrence of `marker` in `text`.
std::uint32_t LineOf(const std::string& text, std::string_view marker) {
  const std::size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << "no `" << marker << "` in the text";
  if (at == std::string::npos) return 0;
  return 1 + static_cast<std::uint32_t>(std::count(text.begin(), text.begin() + at, '\n'));
}

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

struct Loaded {
  SourceManager sources;
  DiagnosticSink sink;
  std::optional<RobotModel> robot;

  std::vector<const Diagnostic*> Of(Code code) const {
    std::vector<const Diagnostic*> out;
    for (const Diagnostic& d : sink.diagnostics()) {
      if (d.code == code) out.push_back(&d);
    }
    return out;
  }
  std::size_t Errors() const { return sink.ErrorCount(); }
  std::uint32_t Line(const Span& span) const {
    return span.valid() ? sources.file(span.file).Locate(span.begin).line : 0;
  }
  std::string File(const Span& span) const {
    return span.valid() ? sources.file(span.file).path() : "";
  }
  // A span in a made-up workcell, as the caller passes for `urdf "…"`, `tip`, `mount`, `open`.
  Span Workcell(std::string_view piece) {
    static const std::string kText =
        "robot arm urdf \"arm.urdf\" srdf \"arm.srdf\" tip flange;\n"
        "tool gripper urdf \"gripper.urdf\" mount hand open (10 mm);\n";
    if (workcell_ == kNoFile) workcell_ = sources.Add("cells/Cell.workcell", kText);
    const auto at = static_cast<std::uint32_t>(kText.find(piece));
    return Span{workcell_, at, at + static_cast<std::uint32_t>(piece.size())};
  }
  std::string Dump() const {
    std::string out;
    for (const Diagnostic& d : sink.diagnostics()) {
      out += std::string(Info(d.code).name) + " " + File(d.span) + ":" +
             std::to_string(Line(d.span)) + ": " + d.message + "\n";
      for (const DiagnosticNote& note : d.notes) out += "  note: " + note.message + "\n";
      if (d.help) out += "  help: " + *d.help + "\n";
    }
    return out;
  }

 private:
  FileId workcell_ = kNoFile;
};

std::unique_ptr<Loaded> Load(const fs::path& path, const UrdfOptions& options = {},
                             std::function<Span(Loaded&)> referenced_at = nullptr) {
  auto loaded = std::make_unique<Loaded>();
  const Span at = referenced_at ? referenced_at(*loaded) : Span{};
  loaded->robot = LoadUrdf(path.string(), options, loaded->sources, loaded->sink, at);
  return loaded;
}

UrdfOptions Published() {
  UrdfOptions options;
  options.packages = {{"drake", (kShared / "drake").string()},
                      {"wsg_50_description", (kShared / "wsg_50_description").string()},
                      {"example-robot-data", (kShared / "example-robot-data").string()}};
  return options;
}

UrdfOptions Tip(const std::string& tip) {
  UrdfOptions options;
  options.tip_link = tip;
  return options;
}

const Joint& JointNamed(const RobotModel& robot, const std::string& name) {
  const int j = robot.FindJoint(name);
  EXPECT_GE(j, 0) << name;
  return robot.joints[static_cast<std::size_t>(std::max(j, 0))];
}

// --- joints ---

TEST(RobotJoints, ContinuousJointsAreUnboundedWithTheirOwnOrADefaultVelocity) {
  const auto l = Load(kHand / "urdf/arm_hand.urdf", Tip("flange"));
  ASSERT_TRUE(l->robot) << l->Dump();
  const Joint& j2 = JointNamed(*l->robot, "j2");
  EXPECT_FALSE(j2.bounded());
  EXPECT_EQ(j2.lower, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(j2.upper, std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(j2.velocity, 2.5);  // from its <limit>
  const Joint& j3 = JointNamed(*l->robot, "j3");
  EXPECT_EQ(j3.upper, std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(j3.velocity, 1.0);  // no <limit>: the documented default
  const Joint& j1 = JointNamed(*l->robot, "j1");
  EXPECT_TRUE(j1.bounded());
  EXPECT_DOUBLE_EQ(j1.upper, 2.9);
}

TEST(RobotJoints, MimicJointFollowsItsLeaderAndIsNeverADegreeOfFreedom) {
  std::string urdf = ReadText(kHand / "urdf/arm_hand.urdf");
  const std::string mimic = R"(<mimic joint="finger_joint1" multiplier="1" offset="0"/>)";
  urdf.replace(urdf.find(mimic), mimic.size(),
               R"(<mimic joint="finger_joint1" multiplier="2" offset="0.001"/>)");
  const fs::path path = Write(TestDir() / "urdf/arm_hand.urdf", urdf);
  fs::create_directories(path.parent_path().parent_path() / "meshes");
  fs::copy(kHand / "meshes", path.parent_path().parent_path() / "meshes",
           fs::copy_options::overwrite_existing | fs::copy_options::recursive);

  // On the chain (tip at the left finger): the leader is a degree of freedom.
  const auto on_chain = Load(path, Tip("left_finger"));
  ASSERT_TRUE(on_chain->robot) << on_chain->Dump();
  const RobotModel& robot = *on_chain->robot;
  ASSERT_EQ(robot.dof(), 4u);
  const int leader = robot.FindJoint("finger_joint1");
  const int follower = robot.FindJoint("finger_joint2");
  EXPECT_EQ(robot.joints[follower].mimic, leader);
  EXPECT_EQ(robot.joints[follower].dof, -1);
  EXPECT_EQ(robot.joints[leader].dof, 3);
  Eigen::VectorXd q(4);
  q << 0.1, 0.2, 0.3, 0.015;
  EXPECT_DOUBLE_EQ(robot.JointValue(leader, q), 0.015);
  EXPECT_DOUBLE_EQ(robot.JointValue(follower, q), 2 * 0.015 + 0.001);
  EXPECT_DOUBLE_EQ(robot.JointValue(robot.FindJoint("j2"), q), 0.2);
  // LinkPoses moves the right finger by the mimic value along -y of the hand.
  const std::vector<Eigen::Isometry3d> X = robot.LinkPoses(q);
  const Eigen::Isometry3d X_HR =
      X[robot.FindLink("hand")].inverse() * X[robot.FindLink("right_finger")];
  EXPECT_NEAR(X_HR.translation().y(), -0.01 - 0.031, 1e-12);

  // Off the chain (the chain ends at the flange): the follower takes its leader's position.
  UrdfOptions tool = Tip("flange");
  tool.open = {0.01};
  const auto off_chain = Load(path, tool);
  ASSERT_TRUE(off_chain->robot) << off_chain->Dump();
  const RobotModel& gripper = *off_chain->robot;
  EXPECT_EQ(gripper.dof(), 3u);
  EXPECT_DOUBLE_EQ(gripper.JointValue(gripper.FindJoint("finger_joint2"), Eigen::VectorXd::Zero(3)),
                   0.021);
  EXPECT_DOUBLE_EQ(gripper.joints[gripper.FindJoint("finger_joint2")].fixed_value, 0.021);
}

// --- chain selection ---

TEST(RobotChain, AnExplicitTipEndsTheChain) {
  const auto l = Load(kHand / "urdf/arm_hand.urdf", Tip("flange"));
  ASSERT_TRUE(l->robot) << l->Dump();
  const RobotModel& robot = *l->robot;
  EXPECT_EQ(robot.links[robot.tip_link].name, "flange");
  ASSERT_EQ(robot.dof(), 3u);
  EXPECT_EQ(robot.joints[robot.dof_joints[0]].name, "j1");
  EXPECT_EQ(robot.joints[robot.dof_joints[2]].name, "j3");
  EXPECT_EQ(robot.joints[robot.dof_joints[2]].dof, 2);
  EXPECT_EQ(JointNamed(robot, "finger_joint1").dof, -1);
  EXPECT_EQ(l->Errors(), 0u) << l->Dump();
}

TEST(RobotChain, AnUnknownTipIsLR610AtTheTipWithTheLinksAndASuggestion) {
  UrdfOptions options = Tip("flang");
  auto l = std::make_unique<Loaded>();
  options.tip_span = l->Workcell("tip flange");
  l->robot = LoadUrdf((kHand / "urdf/arm_hand.urdf").string(), options, l->sources, l->sink,
                      l->Workcell("urdf \"arm.urdf\""));
  EXPECT_FALSE(l->robot);
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_EQ(found[0]->span, options.tip_span);
  EXPECT_NE(found[0]->message.find("has no link `flang`"), std::string::npos);
  EXPECT_EQ(found[0]->help.value_or(""), "did you mean `flange`?");
  ASSERT_FALSE(found[0]->notes.empty());
  EXPECT_NE(found[0]->notes[0].message.find("`link1`"), std::string::npos);
  EXPECT_NE(found[0]->notes[0].message.find("`camera`"), std::string::npos);
  EXPECT_EQ(l->Line(found[0]->notes[0].span), 5u);  // the URDF's <robot>
}

TEST(RobotChain, TheMountLinkEndsTheChainWhenAJointMovesIt) {
  UrdfOptions options;
  options.mount_link = "hand";
  const auto l = Load(kHand / "urdf/arm_hand.urdf", options);
  ASSERT_TRUE(l->robot) << l->Dump();
  EXPECT_EQ(l->robot->links[l->robot->tip_link].name, "hand");
  EXPECT_EQ(l->robot->dof(), 3u);
}

TEST(RobotChain, AnUnknownMountLinkIsLR610AtTheMountWithASuggestion) {
  UrdfOptions options;
  options.mount_link = "hnd";
  auto l = std::make_unique<Loaded>();
  options.mount_span = l->Workcell("mount hand");
  l->robot = LoadUrdf((kHand / "urdf/arm_hand.urdf").string(), options, l->sources, l->sink,
                      l->Workcell("urdf \"arm.urdf\""));
  EXPECT_FALSE(l->robot);
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_EQ(found[0]->span, options.mount_span);
  EXPECT_NE(found[0]->message.find("no link `hnd` to mount the tool on"), std::string::npos);
  EXPECT_EQ(found[0]->help.value_or(""), "did you mean `hand`?");
  ASSERT_EQ(found[0]->notes.size(), 1u);
  EXPECT_EQ(found[0]->notes[0].message,
            "its links are `base`, `link1`, `link2`, `link3`, `flange`, `hand`, `camera`, "
            "`left_finger`, `right_finger` and `tcp`");
}

// `lightrocks robot acm --mount` with a link the robot does not have: the same list and
// suggestion as a workcell's `mount` (it said only "give `--mount` one of the robot's links").
TEST(RobotChain, AnUnknownAcmMountLinkListsTheRobotsLinks) {
  SourceManager sources;
  DiagnosticSink sink;
  CollisionMatrixOptions options;
  options.robot_urdf = (kHand / "urdf/arm_hand.urdf").string();
  options.tool_urdf = (kHand / "urdf/offset_gripper.urdf").string();
  options.mount_link = "flang";
  options.samples = 1;
  EXPECT_FALSE(ComputeCollisionMatrix(options, sources, sink));
  std::vector<const Diagnostic*> found;
  for (const Diagnostic& d : sink.diagnostics()) {
    if (d.code == Code::LR610) found.push_back(&d);
  }
  ASSERT_EQ(found.size(), 1u);
  const Diagnostic& d = *found[0];
  EXPECT_EQ(d.message, "robot `arm_hand` has no link `flang` to mount the tool on");
  ASSERT_EQ(d.notes.size(), 1u);
  EXPECT_EQ(d.notes[0].message,
            "its links are `base`, `link1`, `link2`, `link3`, `flange`, `hand`, `camera`, "
            "`left_finger`, `right_finger` and `tcp`");
  EXPECT_EQ(d.help.value_or(""), "did you mean `--mount flange`?");
}

TEST(RobotChain, SeveralMovingLeavesAreLR610NamingThemAndAFlange) {
  auto l = std::make_unique<Loaded>();
  const Span urdf_span = l->Workcell("urdf \"arm.urdf\"");
  l->robot = LoadUrdf((kHand / "urdf/arm_hand.urdf").string(), UrdfOptions{}, l->sources, l->sink,
                      urdf_span);
  EXPECT_FALSE(l->robot);
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_EQ(found[0]->span, urdf_span);
  EXPECT_NE(found[0]->message.find("robot `arm_hand` branches into several moving chains"),
            std::string::npos)
      << found[0]->message;
  ASSERT_EQ(found[0]->notes.size(), 1u);
  EXPECT_NE(found[0]->notes[0].message.find("`left_finger` and `right_finger`"), std::string::npos)
      << found[0]->notes[0].message;
  EXPECT_EQ(l->Line(found[0]->notes[0].span), 5u);
  // The first frame after the last shared joint, and the link where the chains part.
  EXPECT_NE(found[0]->help.value_or("").find("`tip flange` or `tip hand`"), std::string::npos)
      << found[0]->help.value_or("");
}

TEST(RobotChain, TheUniqueMovingLeafEndsTheChain) {
  const fs::path path = Write(TestDir() / "arm.urdf", R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/><link name="a"/><link name="b"/><link name="flange"/><link name="sensor"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="f" type="fixed"><parent link="b"/><child link="flange"/></joint>
  <joint name="s" type="fixed"><parent link="a"/><child link="sensor"/></joint>
</robot>
)");
  const auto l = Load(path);
  ASSERT_TRUE(l->robot) << l->Dump();
  EXPECT_EQ(l->robot->links[l->robot->tip_link].name, "b");
  EXPECT_EQ(l->robot->dof(), 2u);
}

TEST(RobotChain, AToolHasNoDegreesOfFreedom) {
  UrdfOptions tool;
  tool.chain = false;
  const auto l = Load(kHand / "urdf/arm_hand.urdf", tool);
  ASSERT_TRUE(l->robot) << l->Dump();
  EXPECT_EQ(l->robot->dof(), 0u);
  for (const Joint& joint : l->robot->joints) EXPECT_EQ(joint.dof, -1) << joint.name;
}

// --- joints off the chain ---

TEST(RobotOffChain, OpenValuesPlaceTheJointsOffTheChainInUrdfOrder) {
  UrdfOptions tool = Tip("flange");
  tool.open = {0.01};
  const auto l = Load(kHand / "urdf/arm_hand.urdf", tool);
  ASSERT_TRUE(l->robot) << l->Dump();
  EXPECT_EQ(l->Errors(), 0u) << l->Dump();
  EXPECT_DOUBLE_EQ(JointNamed(*l->robot, "finger_joint1").fixed_value, 0.01);
  EXPECT_DOUBLE_EQ(
      l->robot->JointValue(l->robot->FindJoint("finger_joint2"), Eigen::VectorXd::Zero(3)), 0.01);
  // As a tool every moving joint is off the chain: the shoulder, the two continuous joints (any
  // value) and the finger, in URDF order.
  UrdfOptions rigid;
  rigid.chain = false;
  rigid.open = {0.5, 7.0, -1.0, 0.02};
  const auto t = Load(kHand / "urdf/arm_hand.urdf", rigid);
  ASSERT_TRUE(t->robot);
  EXPECT_EQ(t->Errors(), 0u) << t->Dump();
  EXPECT_DOUBLE_EQ(JointNamed(*t->robot, "j2").fixed_value, 7.0);
  EXPECT_DOUBLE_EQ(JointNamed(*t->robot, "finger_joint1").fixed_value, 0.02);
  // Without `open` the continuous joints off the chain stay at 0.
  rigid.open.clear();
  const auto measured = Load(kHand / "urdf/arm_hand.urdf", rigid);
  ASSERT_TRUE(measured->robot);
  EXPECT_EQ(JointNamed(*measured->robot, "j2").fixed_value, 0.0);
}

TEST(RobotOffChain, OpenWithTheWrongCountIsLR610AtOpen) {
  UrdfOptions tool = Tip("flange");
  tool.open = {0.01, 0.02};
  auto l = std::make_unique<Loaded>();
  tool.open_span = l->Workcell("open (10 mm)");
  l->robot = LoadUrdf((kHand / "urdf/arm_hand.urdf").string(), tool, l->sources, l->sink, {});
  ASSERT_TRUE(l->robot) << l->Dump();  // reported; the measured opening is used
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_EQ(found[0]->span, tool.open_span);
  EXPECT_NE(found[0]->message.find("`open` gives 2 values; `arm_hand` has 1 moving joint to "
                                   "place, in URDF order `finger_joint1`"),
            std::string::npos)
      << found[0]->message;
  EXPECT_DOUBLE_EQ(JointNamed(*l->robot, "finger_joint1").fixed_value, 0.04);
}

TEST(RobotOffChain, OpenOutsideTheLimitsIsLR610AtOpen) {
  UrdfOptions tool = Tip("flange");
  tool.open = {0.05};
  auto l = std::make_unique<Loaded>();
  tool.open_span = l->Workcell("open (10 mm)");
  l->robot = LoadUrdf((kHand / "urdf/arm_hand.urdf").string(), tool, l->sources, l->sink, {});
  ASSERT_TRUE(l->robot);
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_EQ(found[0]->span, tool.open_span);
  EXPECT_NE(found[0]->message.find("puts joint `finger_joint1` at 50 mm; its limits are 0 mm to "
                                   "40 mm"),
            std::string::npos)
      << found[0]->message;
}

TEST(RobotOffChain, WithoutOpenTheFingersGoWherePutsThemFarthestApart) {
  UrdfOptions tool;
  tool.chain = false;
  const auto l = Load(kHand / "urdf/offset_gripper.urdf", tool);
  ASSERT_TRUE(l->robot) << l->Dump();
  // All at upper (the old rule) would leave the left finger 2 mm from the middle.
  EXPECT_DOUBLE_EQ(JointNamed(*l->robot, "left_joint").fixed_value, -0.05);
  EXPECT_DOUBLE_EQ(JointNamed(*l->robot, "right_joint").fixed_value, 0.05);
  const auto hand = Load(kHand / "urdf/arm_hand.urdf", tool);
  ASSERT_TRUE(hand->robot);
  EXPECT_DOUBLE_EQ(JointNamed(*hand->robot, "finger_joint1").fixed_value, 0.04);
}

// --- SRDF ---

TEST(RobotSrdf, DisableCollisionsAndGroupStatesAreRead) {
  UrdfOptions options = Tip("flange");
  options.srdf_path = (kHand / "srdf/arm_hand.srdf").string();
  const auto l = Load(kHand / "urdf/arm_hand.urdf", options);
  ASSERT_TRUE(l->robot) << l->Dump();
  EXPECT_EQ(l->Errors(), 0u) << l->Dump();
  ASSERT_EQ(l->robot->filtered_pairs.size(), 2u);
  const FilteredPair& pair = l->robot->filtered_pairs[1];
  EXPECT_EQ(pair.link_a, "left_finger");
  EXPECT_EQ(pair.link_b, "right_finger");
  EXPECT_EQ(pair.reason, "Never");
  EXPECT_EQ(l->File(pair.span), (kHand / "srdf/arm_hand.srdf").lexically_normal().string());
  EXPECT_EQ(l->Line(pair.span), 13u);
  ASSERT_EQ(l->robot->named_states.size(), 1u);
  const NamedState& home = l->robot->named_states[0];
  EXPECT_EQ(home.name, "home");
  EXPECT_EQ(l->Line(home.span), 7u);
  ASSERT_EQ(home.values.size(), 3u);
  EXPECT_EQ(home.values[1].first, "j2");
  EXPECT_DOUBLE_EQ(home.values[1].second, 0.5);
}

TEST(RobotSrdf, BadEntriesAreLR610AtTheirLinesAndTheRestIsKept) {
  const std::string srdf = R"(<?xml version="1.0"?>
<robot name="arm_hand">
  <group_state name="home" group="arm">
    <joint name="j1" value="0.25"/>
    <joint name="j9" value="0"/>
    <joint name="j2" value="nan"/>
    <joint name="j3" value="fast"/>
  </group_state>
  <disable_collisions link1="link1" link2="lnk2" reason="Adjacent"/>
  <disable_collisions link1="hand" link2="left_finger" reason="Adjacent"/>
</robot>
)";
  const fs::path path = Write(TestDir() / "arm_hand.srdf", srdf);
  UrdfOptions options = Tip("flange");
  options.srdf_path = path.string();
  auto l = std::make_unique<Loaded>();
  options.srdf_referenced_at = l->Workcell("srdf \"arm.srdf\"");
  l->robot = LoadUrdf((kHand / "urdf/arm_hand.urdf").string(), options, l->sources, l->sink, {});
  ASSERT_TRUE(l->robot) << l->Dump();  // a bad SRDF does not make the robot unusable
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 4u) << l->Dump();
  const std::vector<std::string> markers = {"j9", "nan", "fast", "lnk2"};
  for (std::size_t i = 0; i < markers.size(); ++i) {
    EXPECT_EQ(l->File(found[i]->span), path.lexically_normal().string());
    EXPECT_EQ(l->Line(found[i]->span), LineOf(srdf, markers[i])) << found[i]->message;
    ASSERT_EQ(found[i]->notes.size(), 1u);
    EXPECT_EQ(found[i]->notes[0].span, options.srdf_referenced_at);
  }
  EXPECT_NE(found[0]->message.find("joint `j9`, which robot `arm_hand` does not have"),
            std::string::npos);
  EXPECT_EQ(found[3]->help.value_or(""), "did you mean `link2`?");
  ASSERT_EQ(l->robot->named_states.size(), 1u);
  ASSERT_EQ(l->robot->named_states[0].values.size(), 1u);
  EXPECT_DOUBLE_EQ(l->robot->named_states[0].values[0].second, 0.25);
  ASSERT_EQ(l->robot->filtered_pairs.size(), 1u);
  EXPECT_EQ(l->robot->filtered_pairs[0].link_a, "hand");
}

TEST(RobotSrdf, MalformedOrUnreadableSrdfIsLR610AndTheRobotStaysUsable) {
  const std::string srdf =
      "<?xml version=\"1.0\"?>\n<robot name=\"arm_hand\">\n"
      "  <disable_collisions link1=\"a\" link2=\"b\">\n</robot>\n";
  const fs::path path = Write(TestDir() / "broken.srdf", srdf);
  UrdfOptions options = Tip("flange");
  options.srdf_path = path.string();
  auto l = std::make_unique<Loaded>();
  options.srdf_referenced_at = l->Workcell("srdf \"arm.srdf\"");
  l->robot = LoadUrdf((kHand / "urdf/arm_hand.urdf").string(), options, l->sources, l->sink, {});
  ASSERT_TRUE(l->robot);
  auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_NE(found[0]->message.find("not well-formed XML"), std::string::npos);
  EXPECT_EQ(l->Line(found[0]->span), 4u);  // where pugixml finds the mismatched end tag
  EXPECT_EQ(found[0]->notes.at(0).span, options.srdf_referenced_at);

  options.srdf_path = (TestDir() / "absent.srdf").string();
  auto absent = std::make_unique<Loaded>();
  options.srdf_referenced_at = absent->Workcell("srdf \"arm.srdf\"");
  absent->robot =
      LoadUrdf((kHand / "urdf/arm_hand.urdf").string(), options, absent->sources, absent->sink, {});
  ASSERT_TRUE(absent->robot);
  found = absent->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << absent->Dump();
  EXPECT_EQ(found[0]->span, options.srdf_referenced_at);
  EXPECT_NE(found[0]->message.find("cannot read SRDF"), std::string::npos);
}

// --- drake collision filter groups ---

TEST(RobotDrakeFilters, AnUnknownMemberIsLR610AtItsLine) {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="arm" xmlns:drake="http://drake.mit.edu">
  <link name="base"/><link name="a"/><link name="b"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <drake:collision_filter_group name="ab">
    <drake:member link="a"/>
    <drake:member link="bb"/>
    <drake:ignored_collision_filter_group name="base_group"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="base_group">
    <drake:member link="base"/>
    <drake:member link="b"/>
    <drake:ignored_collision_filter_group name="nothing"/>
  </drake:collision_filter_group>
</robot>
)";
  const auto l = Load(Write(TestDir() / "arm.urdf", urdf));
  ASSERT_TRUE(l->robot) << l->Dump();
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 2u) << l->Dump();
  EXPECT_EQ(l->Line(found[0]->span), LineOf(urdf, "link=\"bb\""));
  EXPECT_EQ(found[0]->help.value_or(""), "did you mean `b`?");
  EXPECT_EQ(l->Line(found[1]->span), LineOf(urdf, "name=\"nothing\""));
  ASSERT_EQ(l->robot->filtered_pairs.size(), 2u);
  EXPECT_EQ(l->robot->filtered_pairs[0].link_a, "a");
  EXPECT_EQ(l->robot->filtered_pairs[0].link_b, "base");
  EXPECT_EQ(l->robot->filtered_pairs[0].reason, "drake groups `ab` and `base_group`");
  EXPECT_EQ(l->Line(l->robot->filtered_pairs[0].span), LineOf(urdf, "name=\"ab\""));
  EXPECT_EQ(l->robot->filtered_pairs[1].link_b, "b");
}

// --- mesh paths ---

TEST(RobotMeshPaths, RelativePathsStayInsideTheDescriptionPackage) {
  // arm_hand.urdf sits in hand_description/urdf/ and names ../meshes/tetra.stl.
  const auto l = Load(kHand / "urdf/arm_hand.urdf", Tip("flange"));
  ASSERT_TRUE(l->robot) << l->Dump();
  const Link& link3 = l->robot->links[l->robot->FindLink("link3")];
  ASSERT_EQ(link3.shapes.size(), 1u);
  EXPECT_EQ(link3.shapes[0].mesh_file, fs::canonical(kHand / "meshes/tetra.stl").string());
  ASSERT_TRUE(link3.shapes[0].mesh);
  EXPECT_EQ(link3.shapes[0].mesh->triangles.size(), 4u);
  EXPECT_NEAR(link3.shapes[0].mesh->bounds.max().x(), 0.01, 1e-12);  // 10 mm, scaled 0.001
  // The visual mesh `../meshes/visual/not_shipped.dae` does not exist: not an error.
  EXPECT_EQ(l->Errors(), 0u) << l->Dump();
}

TEST(RobotMeshPaths, ARelativePathOutOfAFolderNotNamedUrdfIsRefusedUnlessAllowed) {
  const fs::path dir = TestDir();
  fs::copy_file(kHand / "meshes/tetra.stl", dir / "tetra.stl");
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="one">
  <link name="base">
    <collision><geometry><mesh filename="../tetra.stl"/></geometry></collision>
  </link>
</robot>
)";
  const fs::path path = Write(dir / "robot/one.urdf", urdf);
  const auto refused = Load(path);
  EXPECT_FALSE(refused->robot);
  const auto found = refused->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << refused->Dump();
  EXPECT_EQ(refused->Line(found[0]->span), 4u);
  EXPECT_NE(found[0]->message.find("lies outside the folders meshes may come from"),
            std::string::npos);
  EXPECT_NE(found[0]->message.find("`" + fs::canonical(dir / "robot").string() +
                                   "` (the robot description's folder)"),
            std::string::npos)
      << found[0]->message;

  UrdfOptions options;
  options.allowed_dirs = {dir.string()};
  const auto allowed = Load(path, options);
  EXPECT_TRUE(allowed->robot) << allowed->Dump();
}

TEST(RobotMeshPaths, FileUrisFollowTheSameRule) {
  const fs::path dir = TestDir();
  const std::string mesh = "file://" + fs::canonical(kHand / "meshes/tetra.stl").string();
  const fs::path path = Write(dir / "one.urdf", R"(<?xml version="1.0"?>
<robot name="one">
  <link name="base">
    <collision><geometry><mesh filename=")" + mesh + R"("/></geometry></collision>
  </link>
</robot>
)");
  const auto refused = Load(path);
  EXPECT_FALSE(refused->robot);
  ASSERT_EQ(refused->Of(Code::LR610).size(), 1u) << refused->Dump();
  EXPECT_NE(refused->Of(Code::LR610)[0]->message.find("outside"), std::string::npos);
  UrdfOptions options;
  options.allowed_dirs = {kFixtures.string()};
  EXPECT_TRUE(Load(path, options)->robot);
}

TEST(RobotMeshPaths, ASymbolicLinkOutOfTheDescriptionIsRefused) {
  const fs::path dir = TestDir();
  fs::create_directories(dir / "robot");
  fs::create_symlink(fs::canonical(kHand / "meshes/tetra.stl"), dir / "robot/tetra.stl");
  const fs::path path = Write(dir / "robot/one.urdf", R"(<?xml version="1.0"?>
<robot name="one">
  <link name="base">
    <collision><geometry><mesh filename="tetra.stl"/></geometry></collision>
  </link>
</robot>
)");
  const auto l = Load(path);
  EXPECT_FALSE(l->robot);
  ASSERT_EQ(l->Of(Code::LR610).size(), 1u) << l->Dump();
  EXPECT_NE(l->Of(Code::LR610)[0]->message.find("outside"), std::string::npos);
}

std::string PackageUrdf(const std::string& uri) {
  return R"(<?xml version="1.0"?>
<robot name="one">
  <link name="base">
    <collision><geometry><mesh filename=")" +
         uri + R"("/></geometry></collision>
  </link>
</robot>
)";
}

TEST(RobotMeshPaths, PackagesResolveThroughOptionsThenRosPackagePath) {
  const fs::path dir = TestDir();
  const fs::path path =
      Write(dir / "one.urdf", PackageUrdf("package://lr_test_meshes/meshes/tetra.stl"));
  {
    // By the <name> in package.xml, two levels below the root.
    const ScopedEnv env("ROS_PACKAGE_PATH", "/nonexistent:" + (kFixtures / "ros").string());
    const auto l = Load(path);
    ASSERT_TRUE(l->robot) << l->Dump();
    EXPECT_EQ(l->robot->links[0].shapes.at(0).mesh_file,
              fs::canonical(kFixtures / "ros/src/meshes_pkg/meshes/tetra.stl").string());
  }
  {
    // By the folder's name directly under a root (its package.xml names another package).
    const fs::path by_folder =
        Write(dir / "two.urdf", PackageUrdf("package://meshes_pkg/meshes/tetra.stl"));
    const ScopedEnv env("ROS_PACKAGE_PATH", (kFixtures / "ros/src").string());
    EXPECT_TRUE(Load(by_folder)->robot);
  }
  {
    // `--package` comes first.
    const ScopedEnv env("ROS_PACKAGE_PATH", "/nonexistent");
    UrdfOptions options;
    options.packages = {{"lr_test_meshes", (kHand).string()}};
    const fs::path other =
        Write(dir / "three.urdf", PackageUrdf("package://lr_test_meshes/meshes/tetra.stl"));
    const auto l = Load(other, options);
    ASSERT_TRUE(l->robot) << l->Dump();
    EXPECT_EQ(l->robot->links[0].shapes.at(0).mesh_file,
              fs::canonical(kHand / "meshes/tetra.stl").string());
  }
}

TEST(RobotMeshPaths, AnUnknownPackageOrAMissingMeshNamesTheUriAndWhatWasSearched) {
  const fs::path dir = TestDir();
  const std::string urdf = PackageUrdf("package://nowhere/meshes/tetra.stl");
  const fs::path path = Write(dir / "one.urdf", urdf);
  ::unsetenv("ROS_PACKAGE_PATH");
  UrdfOptions options;
  options.packages = {{"drake", dir.string()}};
  const auto l = Load(path, options);
  EXPECT_FALSE(l->robot);
  auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_EQ(l->Line(found[0]->span), 4u);
  EXPECT_NE(found[0]->message.find("mesh `package://nowhere/meshes/tetra.stl` of link `base` "
                                   "cannot be found: package `nowhere` is not known (the "
                                   "`--package` names are `drake`, and `ROS_PACKAGE_PATH` is not "
                                   "set)"),
            std::string::npos)
      << found[0]->message;

  const fs::path missing = Write(dir / "two.urdf", PackageUrdf("package://drake/meshes/none.stl"));
  const auto m = Load(missing, options);
  found = m->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << m->Dump();
  EXPECT_NE(found[0]->message.find("`package://drake/meshes/none.stl`"), std::string::npos);
  EXPECT_NE(found[0]->message.find("does not exist (package `drake` is `"), std::string::npos)
      << found[0]->message;
}

// --- xacro ---

fs::path FakeXacro(const fs::path& dir, const std::string& body) {
  const fs::path script = Write(dir / "bin/xacro", "#!/bin/sh\n" + body + "\n");
  fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  return script.parent_path();
}

TEST(RobotXacro, WithoutXacroAMacroFileIsLR610WithTheCommandThatExpandsIt) {
  const fs::path dir = TestDir();
  fs::create_directories(dir / "empty");
  const ScopedEnv env("PATH", (dir / "empty").string());
  const auto l = Load(kHand / "urdf/arm.urdf.xacro");
  EXPECT_FALSE(l->robot);
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_EQ(l->Line(found[0]->span), 3u);  // its <robot>
  EXPECT_NE(found[0]->message.find("`arm.urdf.xacro` is a xacro macro file, not a URDF"),
            std::string::npos)
      << found[0]->message;
  EXPECT_NE(found[0]->help.value_or("").find("expand it with `xacro arm.urdf.xacro > arm.urdf`"),
            std::string::npos);

  // A `.urdf` whose root declares xacro and uses it is a macro file too.
  const fs::path disguised = Write(dir / "arm.urdf", ReadText(kHand / "urdf/arm.urdf.xacro"));
  const auto d = Load(disguised);
  EXPECT_FALSE(d->robot);
  ASSERT_EQ(d->Of(Code::LR610).size(), 1u) << d->Dump();
  EXPECT_NE(d->Of(Code::LR610)[0]->message.find("xacro macro file"), std::string::npos);
}

TEST(RobotXacro, XacroOnPathExpandsTheFileInItsFolder) {
  const fs::path dir = TestDir();
  const fs::path bin =
      FakeXacro(dir, "sed -e '/xacro:/d' \"$1\"\necho \"<!-- cwd $(pwd) -->\"\necho noise >&2");
  const ScopedEnv env("PATH", bin.string() + ":" + std::getenv("PATH"));
  const auto l = Load(kHand / "urdf/arm.urdf.xacro");
  ASSERT_TRUE(l->robot) << l->Dump();
  EXPECT_EQ(l->robot->dof(), 1u);
  const SourceFile& file = l->sources.file(l->robot->file_id);
  EXPECT_EQ(file.path(), (kHand / "urdf/arm.urdf.xacro").lexically_normal().string());
  EXPECT_NE(file.text().find("<!-- cwd " + fs::canonical(kHand / "urdf").string() + " -->"),
            std::string::npos)
      << file.text();
  EXPECT_EQ(file.text().find("xacro:property"), std::string::npos);
}

TEST(RobotXacro, AFailingOrHangingXacroIsLR610) {
  const fs::path dir = TestDir();
  {
    const ScopedEnv env("PATH",
                        FakeXacro(dir / "fail", "exit 3").string() + ":" + std::getenv("PATH"));
    const auto l = Load(kHand / "urdf/arm.urdf.xacro");
    EXPECT_FALSE(l->robot);
    ASSERT_EQ(l->Of(Code::LR610).size(), 1u) << l->Dump();
    EXPECT_NE(l->Of(Code::LR610)[0]->message.find("exit status 3"), std::string::npos);
  }
  {
    const ScopedEnv env("PATH",
                        FakeXacro(dir / "hang", "sleep 30").string() + ":" + std::getenv("PATH"));
    UrdfOptions options;
    options.xacro_timeout_seconds = 0.3;
    const auto l = Load(kHand / "urdf/arm.urdf.xacro", options);
    EXPECT_FALSE(l->robot);
    ASSERT_EQ(l->Of(Code::LR610).size(), 1u) << l->Dump();
    EXPECT_NE(l->Of(Code::LR610)[0]->message.find("xacro did not finish within 0.3 s"),
              std::string::npos)
        << l->Of(Code::LR610)[0]->message;
  }
}

// --- LR617 ---

TEST(RobotLinksWithoutCollision, OneNoteListsTheLinksThatHaveAVisualOrAMass) {
  const auto l = Load(kHand / "urdf/arm_hand.urdf", Tip("flange"));
  ASSERT_TRUE(l->robot);
  const auto found = l->Of(Code::LR617);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_EQ(found[0]->severity, Severity::kNote);
  EXPECT_EQ(l->Line(found[0]->span), 5u);
  EXPECT_NE(found[0]->message.find("2 links of robot `arm_hand`, `base` and `camera`, have a "
                                   "visual or a mass but no `<collision>`"),
            std::string::npos)
      << found[0]->message;
}

// --- meshes ---

TEST(Meshes, StlObjAndColladaLoadScaledAndAreCached) {
  const MeshLoad stl = LoadMesh((kHand / "meshes/tetra.stl").string(), Eigen::Vector3d(1, 2, 3));
  ASSERT_TRUE(stl.mesh) << stl.problem;
  EXPECT_EQ(stl.mesh->triangles.size(), 4u);
  EXPECT_DOUBLE_EQ(stl.mesh->bounds.max().y(), 20.0);
  EXPECT_DOUBLE_EQ(stl.mesh->bounds.max().z(), 30.0);
  EXPECT_EQ(LoadMesh((kHand / "meshes/tetra.stl").string(), Eigen::Vector3d(1, 2, 3)).mesh,
            stl.mesh);  // the same object: read once
  EXPECT_NE(LoadMesh((kHand / "meshes/tetra.stl").string(), Eigen::Vector3d(1, 1, 1)).mesh,
            stl.mesh);

  const MeshLoad obj =
      LoadMesh((kHand / "meshes/finger.obj").string(), Eigen::Vector3d::Constant(0.001));
  ASSERT_TRUE(obj.mesh) << obj.problem;
  EXPECT_EQ(obj.mesh->triangles.size(), 12u);
  EXPECT_NEAR(obj.mesh->bounds.min().y(), -0.01, 1e-12);
  EXPECT_NEAR(obj.mesh->bounds.max().z(), 0.04, 1e-12);

  // One triangle in a node moved 1 m along x, in a Z-up file (the root's up-axis rotation is
  // not applied, the node's transform is).
  const fs::path dae = Write(TestDir() / "triangle.dae", R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="tri-pos"><float_array id="tri-pos-array" count="9">0 0 0 1 0 0 0 1 0</float_array>
        <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="scene">
    <node id="part"><translate>1 0 0</translate><instance_geometry url="#tri"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)");
  const MeshLoad collada = LoadMesh(dae.string(), Eigen::Vector3d::Ones());
  ASSERT_TRUE(collada.mesh) << collada.problem;
  EXPECT_EQ(collada.mesh->triangles.size(), 1u);
  EXPECT_NEAR(collada.mesh->bounds.min().x(), 1.0, 1e-9);
  EXPECT_NEAR(collada.mesh->bounds.max().y(), 1.0, 1e-9);
  EXPECT_NEAR(collada.mesh->bounds.max().z(), 0.0, 1e-9);
}

TEST(Meshes, ConcurrentLoadsOfOneFileAgree) {
  const fs::path path = TestDir() / "tetra.stl";
  fs::copy_file(kHand / "meshes/tetra.stl", path);
  std::vector<std::shared_ptr<const TriangleMesh>> meshes(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    threads.emplace_back(
        [&, i] { meshes[i] = LoadMesh(path.string(), Eigen::Vector3d::Ones()).mesh; });
  }
  for (std::thread& t : threads) t.join();
  for (const auto& mesh : meshes) {
    ASSERT_TRUE(mesh);
    EXPECT_EQ(mesh->triangles.size(), 4u);
  }
  // After the first insert every load returns the cached mesh.
  EXPECT_EQ(LoadMesh(path.string(), Eigen::Vector3d::Ones()).mesh, meshes[0]);
}

TEST(Meshes, ManyScalesOfOneFileAreEachRightAndBounded) {
  // A fuzzer's stream of scales: every one is right, and the same scale again still gives the
  // same mesh while it is among the last ones kept.
  const fs::path tetra = kHand / "meshes/tetra.stl";
  const MeshLoad unit = LoadMesh(tetra.string(), Eigen::Vector3d::Ones());
  ASSERT_TRUE(unit.mesh) << unit.problem;
  for (int i = 1; i <= 600; ++i) {
    const Eigen::Vector3d scale(1, 1, 1.0 + i * 1e-3);
    const MeshLoad load = LoadMesh(tetra.string(), scale);
    ASSERT_TRUE(load.mesh) << load.problem;
    ASSERT_EQ(load.mesh->vertices.size(), unit.mesh->vertices.size());
    EXPECT_DOUBLE_EQ(load.mesh->bounds.max().z(), unit.mesh->bounds.max().z() * scale.z());
    EXPECT_EQ(LoadMesh(tetra.string(), scale).mesh, load.mesh);
  }
  EXPECT_EQ(LoadMesh(tetra.string(), Eigen::Vector3d::Ones()).mesh, unit.mesh);
  const MeshLoad overflow = LoadMesh(tetra.string(), Eigen::Vector3d(1e308, 1, 1));
  EXPECT_FALSE(overflow.mesh);
  EXPECT_EQ(overflow.problem, "it has a vertex that is not a finite number once scaled");
}

// --- descriptions in memory (UrdfOptions::overlays) ---

TEST(RobotOverlays, UrdfAndSrdfInMemoryNeedNoFile) {
  SourceOverlays overlays;
  const fs::path urdf = kHand / "urdf/unsaved.urdf";  // not on disk: meshes resolve beside it
  const fs::path srdf = kHand / "srdf/unsaved.srdf";
  overlays.Set(urdf.string(), ReadText(kHand / "urdf/arm_hand.urdf"));
  overlays.Set(srdf.string(), R"(<robot name="arm_hand">
  <disable_collisions link1="hand" link2="link3" reason="Adjacent"/>
</robot>
)");
  UrdfOptions options;
  options.overlays = &overlays;
  options.srdf_path = srdf.string();
  options.tip_link = "flange";
  const auto l = Load(urdf, options);
  ASSERT_TRUE(l->robot) << l->Dump();
  EXPECT_EQ(l->Errors(), 0u) << l->Dump();
  EXPECT_EQ(l->sources.file(l->robot->file_id).path(), urdf.lexically_normal().string());
  EXPECT_EQ(l->robot->dof(), 3u);
  const Link& finger = l->robot->links[l->robot->FindLink("left_finger")];
  ASSERT_EQ(finger.shapes.size(), 1u);
  EXPECT_TRUE(finger.shapes[0].mesh);
  ASSERT_EQ(l->robot->filtered_pairs.size(), 1u);
  EXPECT_EQ(l->robot->filtered_pairs[0].link_a, "hand");
  EXPECT_EQ(l->File(l->robot->filtered_pairs[0].span), srdf.lexically_normal().string());
}

TEST(RobotOverlays, AnOverlayStandsInForTheFileOnDisk) {
  SourceOverlays overlays;
  const fs::path urdf = kHand / "urdf/arm_hand.urdf";
  const std::string text = "<?xml version=\"1.0\"?>\n<robot name=\"arm_hand\">\n  <link>\n";
  overlays.Set(urdf.string(), text);
  UrdfOptions options;
  options.overlays = &overlays;
  const auto l = Load(urdf, options);
  EXPECT_FALSE(l->robot);
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_NE(found[0]->message.find("not well-formed XML"), std::string::npos);
  // At the overlay's text (3 lines), not the file's.
  EXPECT_EQ(l->sources.file(found[0]->span.file).text(), text);
  EXPECT_LE(l->Line(found[0]->span), 4u);
}

// Found by tests/fuzz/fuzz_urdf.cc: the finding about an empty file had a span one byte past its
// end, which a report would read.
TEST(RobotOverlays, AnEmptyDescriptionIsLR610AtAnEmptySpan) {
  SourceOverlays overlays;
  const fs::path urdf = kHand / "urdf/empty.urdf";
  overlays.Set(urdf.string(), "");
  UrdfOptions options;
  options.overlays = &overlays;
  const auto l = Load(urdf, options);
  EXPECT_FALSE(l->robot);
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_EQ(found[0]->span.begin, 0u);
  EXPECT_EQ(found[0]->span.end, 0u);
}

TEST(RobotOverlays, AXacroTextInMemoryIsRefusedWithoutRunningXacro) {
  const fs::path dir = TestDir();
  // A xacro on PATH that would leave a mark: it must not run.
  const ScopedEnv env("PATH", FakeXacro(dir, "touch \"" + (dir / "ran").string() + "\"").string() +
                                  ":" + std::getenv("PATH"));
  SourceOverlays overlays;
  const fs::path xacro = kHand / "urdf/unsaved.urdf.xacro";
  overlays.Set(xacro.string(), ReadText(kHand / "urdf/arm.urdf.xacro"));
  UrdfOptions options;
  options.overlays = &overlays;
  const auto l = Load(xacro, options);
  EXPECT_FALSE(l->robot);
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_NE(found[0]->message.find("`unsaved.urdf.xacro` is a xacro macro file whose text is "
                                   "held in memory, and xacro expands only files"),
            std::string::npos)
      << found[0]->message;
  EXPECT_NE(found[0]->help.value_or("").find("save it"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "ran"));
}

// A binary STL whose header claims `count` triangles, with room for `stored`.
fs::path BinaryStl(const fs::path& path, std::uint32_t count, std::uint32_t stored) {
  std::string bytes(80, ' ');
  for (int i = 0; i < 4; ++i) bytes += static_cast<char>((count >> (8 * i)) & 0xff);
  bytes += std::string(50 * static_cast<std::size_t>(stored), '\0');
  return Write(path, bytes);
}

TEST(Meshes, HugeOrEmptyMeshesAreRefusedWithoutImportingThem) {
  const fs::path dir = TestDir();
  const MeshLoad claimed =
      LoadMesh(BinaryStl(dir / "huge.stl", 10'000'000, 1).string(), Eigen::Vector3d::Ones());
  EXPECT_FALSE(claimed.mesh);
  EXPECT_EQ(claimed.problem,
            "its binary STL header counts 10,000,000 triangles; meshes of more "
            "than 2,000,000 are refused");
  const MeshLoad truncated =
      LoadMesh(BinaryStl(dir / "short.stl", 1000, 2).string(), Eigen::Vector3d::Ones());
  EXPECT_NE(truncated.problem.find("holds only 2"), std::string::npos) << truncated.problem;

  // A sparse file: 200 MiB long, nothing on disk.
  const fs::path big = dir / "big.obj";
  Write(big, "v 0 0 0\n");
  fs::resize_file(big, std::uintmax_t{200} << 20);
  const MeshLoad large = LoadMesh(big.string(), Eigen::Vector3d::Ones());
  EXPECT_FALSE(large.mesh);
  EXPECT_NE(large.problem.find("209,715,200 bytes"), std::string::npos) << large.problem;

  const MeshLoad lines =
      LoadMesh(Write(dir / "lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n").string(),
               Eigen::Vector3d::Ones());
  EXPECT_FALSE(lines.mesh);
  EXPECT_FALSE(lines.problem.empty());
  EXPECT_EQ(LoadMesh((dir / "absent.stl").string(), Eigen::Vector3d::Ones()).problem,
            "the file does not exist");
  const MeshLoad infinite =
      LoadMesh(Write(dir / "infinite.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n").string(),
               Eigen::Vector3d::Ones());
  EXPECT_FALSE(infinite.mesh);
  EXPECT_EQ(infinite.problem, "it has a vertex that is not a finite number");
}

// --- hostile input: each defect one LR610 at its line ---

std::string Arm() {
  return R"(<?xml version="1.0"?>
<robot name="planar">
  <link name="base"/>
  <link name="upper">
    <collision><origin xyz="0.25 0 0"/><geometry><box size="0.5 0.04 0.04"/></geometry></collision>
  </link>
  <link name="fore">
    <collision><origin xyz="0.25 0 0"/><geometry><box size="0.4 0.04 0.04"/></geometry></collision>
  </link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5" velocity="1" effort="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/><origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1.5" velocity="1" effort="1"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="fore"/><child link="tip"/><origin xyz="0.4 0 0"/>
  </joint>
</robot>
)";
}

struct Defect {
  const char* name;
  const char* from;    // replaced in Arm()…
  const char* to;      // …by this
  const char* marker;  // the finding's line is the line of this text in the result
  const char* says;    // a part of the message
};

// gtest prints a parameter's bytes otherwise, which puts addresses into the test names.
void PrintTo(const Defect& defect, std::ostream* out) { *out << defect.name; }

const Defect kDefects[] = {
    {"MalformedXml", "<link name=\"tip\"/>", "<link name=\"tip\">", "</robot>",
     "not well-formed XML"},
    {"UnknownParentLink", "<parent link=\"upper\"/>", "<parent link=\"uper\"/>",
     "<parent link=\"uper\"/>", "names parent link `uper`, which the URDF does not have"},
    {"JointCycle", "<link name=\"tip\"/>",
     "<link name=\"tip\"/>\n  <joint name=\"loop\" type=\"fixed\"><parent link=\"fore\"/><child "
     "link=\"base\"/></joint>",
     "<joint name=\"loop\"", "joints `loop`, `shoulder` and `elbow` form a cycle"},
    {"SeveralRoots", "<link name=\"tip\"/>", "<link name=\"tip\"/>\n  <link name=\"stray\"/>",
     "<link name=\"stray\"/>", "the robot has 2 root links"},
    {"TwoParents", "<link name=\"tip\"/>",
     "<link name=\"tip\"/>\n  <joint name=\"again\" type=\"fixed\"><parent link=\"base\"/><child "
     "link=\"fore\"/></joint>",
     "<joint name=\"elbow\"", "link `fore` is the child of joint `elbow` and of joint `again`"},
    {"DuplicateLink", "<link name=\"tip\"/>", "<link name=\"tip\"/>\n  <link name=\"tip\" />",
     "<link name=\"tip\" />", "a second link is named `tip`"},
    {"ZeroBox", "<box size=\"0.5 0.04 0.04\"/>", "<box size=\"0.5 0 0.04\"/>", "<box size=\"0.5 0 ",
     "is not positive"},
    {"NegativeCylinder", "<box size=\"0.5 0.04 0.04\"/>",
     "<cylinder radius=\"-0.02\" length=\"0.5\"/>", "<cylinder", "is not positive"},
    {"ZeroSphere", "<box size=\"0.4 0.04 0.04\"/>", "<sphere radius=\"0\"/>", "<sphere",
     "is not positive"},
    {"BoxWithoutSize", "<box size=\"0.4 0.04 0.04\"/>", "<box/>", "<box/>", "has no `size`"},
    {"NanOriginXyz", "<origin xyz=\"0.25 0 0\"/><geometry><box size=\"0.4",
     "<origin xyz=\"nan 0 0\"/><geometry><box size=\"0.4", "nan 0 0", "is not finite"},
    {"InfJointRpy", "<origin xyz=\"0.5 0 0\"/>", "<origin xyz=\"0.5 0 0\" rpy=\"0 inf 0\"/>",
     "rpy=\"0 inf 0\"", "is not finite"},
    {"NotANumber", "<origin xyz=\"0.4 0 0\"/>", "<origin xyz=\"0.4 zero 0\"/>", "0.4 zero",
     "is not a list of numbers"},
    {"TwoNumbersForThree", "<origin xyz=\"0.4 0 0\"/>", "<origin xyz=\"0.4 0\"/>",
     "<origin xyz=\"0.4 0\"/>", "has 2 numbers; it takes 3"},
    {"NanAxis", "<child link=\"upper\"/><axis xyz=\"0 0 1\"/>",
     "<child link=\"upper\"/><axis xyz=\"0 0 nan\"/>", "0 0 nan", "is not finite"},
    {"ZeroAxis", "<child link=\"upper\"/><axis xyz=\"0 0 1\"/>",
     "<child link=\"upper\"/><axis xyz=\"0 0 0\"/>", "0 0 0\"/>", "is zero"},
    {"NanLimit", "upper=\"1.5\" velocity=\"1\" effort=\"1\"/>\n  </joint>\n  <joint name=\"elbow\"",
     "upper=\"nan\" velocity=\"1\" effort=\"1\"/>\n  </joint>\n  <joint name=\"elbow\"",
     "upper=\"nan\"", "is not finite"},
    {"LowerAboveUpper", "lower=\"-1\" upper=\"1.5\"", "lower=\"1.2\" upper=\"0.5\"",
     "lower=\"1.2\"", "lower limit 1.2 rad (68.75°) above its upper limit 0.5 rad (28.65°)"},
    {"NoVelocity", "lower=\"-1\" upper=\"1.5\" velocity=\"1\"", "lower=\"-1\" upper=\"1.5\"",
     "lower=\"-1\" upper=\"1.5\"", "has no velocity limit"},
    {"ZeroVelocity", "lower=\"-1\" upper=\"1.5\" velocity=\"1\"",
     "lower=\"-1\" upper=\"1.5\" velocity=\"0\"", "velocity=\"0\"",
     "has velocity limit 0; motion times need a positive one"},
    {"UnknownJointType", "name=\"elbow\" type=\"revolute\"", "name=\"elbow\" type=\"revolut\"",
     "type=\"revolut\"", "has type `revolut`"},
    {"Capsule", "<box size=\"0.4 0.04 0.04\"/>", "<capsule radius=\"0.02\" length=\"0.4\"/>",
     "<capsule", "is not URDF"},
    {"TwoShapesInOneGeometry", "<box size=\"0.4 0.04 0.04\"/>",
     "<box size=\"0.4 0.04 0.04\"/><sphere radius=\"0.1\"/>", "<sphere", "URDF takes one"},
    {"MimicUnknownLeader", "<limit lower=\"-1\" upper=\"1.5\" velocity=\"1\" effort=\"1\"/>",
     "<limit lower=\"-1\" upper=\"1.5\" velocity=\"1\" effort=\"1\"/><mimic joint=\"shouldr\"/>",
     "<mimic", "mimics joint `shouldr`, which the URDF does not have"},
    {"MimicCycle", "<limit lower=\"-1\" upper=\"1.5\" velocity=\"1\" effort=\"1\"/>",
     "<limit lower=\"-1\" upper=\"1.5\" velocity=\"1\" effort=\"1\"/><mimic joint=\"elbow\"/>",
     "<mimic", "joint `elbow` mimics itself"},
    {"MeshWithoutTriangles", "<box size=\"0.4 0.04 0.04\"/>", "<mesh filename=\"lines.obj\"/>",
     "<mesh", "cannot be used"},
    {"MeshOfTenMillionTriangles", "<box size=\"0.4 0.04 0.04\"/>", "<mesh filename=\"huge.stl\"/>",
     "<mesh", "counts 10,000,000 triangles"},
    {"NanMeshScale", "<box size=\"0.4 0.04 0.04\"/>",
     "<mesh filename=\"tetra.stl\" scale=\"1 nan 1\"/>", "<mesh", "is not finite"},
    {"ZeroMeshScale", "<box size=\"0.4 0.04 0.04\"/>",
     "<mesh filename=\"tetra.stl\" scale=\"1 0 1\"/>", "<mesh", "has a zero factor"},
    {"MeshOutsideTheAllowedFolders", "<box size=\"0.4 0.04 0.04\"/>",
     "<mesh filename=\"../outside.stl\"/>", "<mesh", "lies outside the folders"},
    {"MissingMesh", "<box size=\"0.4 0.04 0.04\"/>", "<mesh filename=\"missing.stl\"/>", "<mesh",
     "cannot be found"},
};

class RobotDefect : public testing::TestWithParam<Defect> {};

TEST_P(RobotDefect, IsOneLR610AtItsLine) {
  const Defect& defect = GetParam();
  std::string urdf = Arm();
  const std::size_t at = urdf.find(defect.from);
  ASSERT_NE(at, std::string::npos) << defect.from;
  urdf.replace(at, std::strlen(defect.from), defect.to);
  const fs::path dir = TestDir() / "robot";
  fs::create_directories(dir);
  fs::copy_file(kHand / "meshes/tetra.stl", dir / "tetra.stl");
  Write(dir / "lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n");
  BinaryStl(dir / "huge.stl", 10'000'000, 1);
  const fs::path path = Write(dir / "arm.urdf", urdf);
  const auto l = Load(path, Tip("tip"));
  EXPECT_FALSE(l->robot);
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_EQ(l->File(found[0]->span), path.lexically_normal().string());
  EXPECT_EQ(l->Line(found[0]->span), LineOf(urdf, defect.marker)) << found[0]->message;
  EXPECT_NE(found[0]->message.find(defect.says), std::string::npos) << found[0]->message;
}

INSTANTIATE_TEST_SUITE_P(Cases, RobotDefect, testing::ValuesIn(kDefects),
                         [](const testing::TestParamInfo<Defect>& info) {
                           return std::string(info.param.name);
                         });

TEST(RobotDefects, AnUnreadableOrHugeFileIsLR610AtTheWorkcell) {
  auto l = std::make_unique<Loaded>();
  const Span at = l->Workcell("urdf \"arm.urdf\"");
  l->robot = LoadUrdf((TestDir() / "absent.urdf").string(), UrdfOptions{}, l->sources, l->sink, at);
  EXPECT_FALSE(l->robot);
  ASSERT_EQ(l->Of(Code::LR610).size(), 1u);
  EXPECT_EQ(l->Of(Code::LR610)[0]->span, at);

  const fs::path big = TestDir() / "big.urdf";
  Write(big, "<robot name=\"big\">");
  fs::resize_file(big, std::uintmax_t{65} << 20);
  auto b = std::make_unique<Loaded>();
  b->robot = LoadUrdf(big.string(), UrdfOptions{}, b->sources, b->sink, at);
  EXPECT_FALSE(b->robot);
  ASSERT_EQ(b->Of(Code::LR610).size(), 1u);
  EXPECT_NE(b->Of(Code::LR610)[0]->message.find("more than 64 MiB"), std::string::npos);
}

// --- the published descriptions ---

const fs::path kIiwa = kShared / "drake/manipulation/models/iiwa_description/urdf";
const fs::path kFranka = kShared / "drake/manipulation/models/franka_description/urdf";
const fs::path kPanda = kShared / "example-robot-data/robots/panda_description";

TEST(PublishedRobots, TheThreeIiwa14VariantsLoad) {
  SKIP_WITHOUT_PUBLISHED_ROBOTS();
  for (const char* variant : {"iiwa14_primitive_collision.urdf", "iiwa14_spheres_collision.urdf",
                              "iiwa14_polytope_collision.urdf"}) {
    SCOPED_TRACE(variant);
    const auto l = Load(kIiwa / variant, Published());
    ASSERT_TRUE(l->robot) << l->Dump();
    EXPECT_EQ(l->Errors(), 0u) << l->Dump();
    EXPECT_EQ(l->robot->dof(), 7u);
    EXPECT_EQ(l->robot->links[l->robot->tip_link].name, "iiwa_link_7");
    EXPECT_NEAR(JointNamed(*l->robot, "iiwa_joint_4").upper, 2.09439510239, 1e-12);
  }
  // The primitive variant's capsule in <self_collision_checking> is ignored; its OBJ meshes load.
  const auto primitive = Load(kIiwa / "iiwa14_primitive_collision.urdf", Published());
  ASSERT_TRUE(primitive->robot);
  const Link& link7 = primitive->robot->links[primitive->robot->FindLink("iiwa_link_7")];
  ASSERT_EQ(link7.shapes.size(), 1u);
  ASSERT_TRUE(link7.shapes[0].mesh);
  EXPECT_GT(link7.shapes[0].mesh->triangles.size(), 10u);
  EXPECT_LT(link7.shapes[0].BoundingRadius(), 0.3);
}

TEST(PublishedRobots, Iiwa14SpheresFilterTheWristPairwise) {
  SKIP_WITHOUT_PUBLISHED_ROBOTS();
  const auto l = Load(kIiwa / "iiwa14_spheres_collision.urdf", Published());
  ASSERT_TRUE(l->robot) << l->Dump();
  const std::vector<FilteredPair>& pairs = l->robot->filtered_pairs;
  ASSERT_EQ(pairs.size(), 3u);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"iiwa_link_5", "iiwa_link_6"},
      {"iiwa_link_5", "iiwa_link_7"},
      {"iiwa_link_6", "iiwa_link_7"}};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(std::make_pair(pairs[i].link_a, pairs[i].link_b), expected[i]);
    EXPECT_EQ(pairs[i].reason, "drake group `wrist`");
    EXPECT_EQ(l->Line(pairs[i].span), 531u);
  }
}

TEST(PublishedRobots, Iiwa14PolytopeGetsOneLR617ForLinks0To6) {
  SKIP_WITHOUT_PUBLISHED_ROBOTS();
  const auto l = Load(kIiwa / "iiwa14_polytope_collision.urdf", Published());
  ASSERT_TRUE(l->robot) << l->Dump();
  const auto found = l->Of(Code::LR617);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_EQ(l->Line(found[0]->span),
            LineOf(ReadText(kIiwa / "iiwa14_polytope_collision.urdf"), "<robot"));
  for (int i = 0; i <= 6; ++i) {
    EXPECT_NE(found[0]->message.find("`iiwa_link_" + std::to_string(i) + "`"), std::string::npos)
        << found[0]->message;
  }
  EXPECT_EQ(found[0]->message.find("`iiwa_link_7`"), std::string::npos);
  EXPECT_EQ(found[0]->message.find("`base`"), std::string::npos);  // a frame
  EXPECT_EQ(found[0]->message.rfind("7 links of robot `iiwa14`", 0), 0u) << found[0]->message;
}

TEST(PublishedRobots, FrankaArmFiltersLink5AgainstLink7AndTheHandOpens) {
  SKIP_WITHOUT_PUBLISHED_ROBOTS();
  const auto arm = Load(kFranka / "panda_arm.urdf", Published());
  ASSERT_TRUE(arm->robot) << arm->Dump();
  EXPECT_EQ(arm->Errors(), 0u) << arm->Dump();
  EXPECT_EQ(arm->robot->dof(), 7u);
  ASSERT_EQ(arm->robot->filtered_pairs.size(), 1u);
  EXPECT_EQ(arm->robot->filtered_pairs[0].link_a, "panda_link5");
  EXPECT_EQ(arm->robot->filtered_pairs[0].link_b, "panda_link7");
  EXPECT_EQ(arm->robot->filtered_pairs[0].reason, "drake group `group_link57`");

  UrdfOptions tool = Published();
  tool.chain = false;
  const auto hand = Load(kFranka / "hand.urdf", tool);
  ASSERT_TRUE(hand->robot) << hand->Dump();
  EXPECT_EQ(hand->Errors(), 0u) << hand->Dump();
  EXPECT_DOUBLE_EQ(JointNamed(*hand->robot, "panda_finger_joint1").fixed_value, 0.04);
  EXPECT_DOUBLE_EQ(JointNamed(*hand->robot, "panda_finger_joint2").fixed_value, 0.04);
}

TEST(PublishedRobots, Wsg50FingersEndUpApart) {
  SKIP_WITHOUT_PUBLISHED_ROBOTS();
  UrdfOptions tool = Published();
  tool.chain = false;
  const fs::path path = kShared / "wsg_50_description/urdf/wsg_50_mesh_collision.urdf";
  const auto l = Load(path, tool);
  ASSERT_TRUE(l->robot) << l->Dump();
  EXPECT_EQ(l->Errors(), 0u) << l->Dump();
  RobotModel& wsg = *l->robot;
  EXPECT_EQ(wsg.links[wsg.root_link].name, "world");
  const Joint& left = JointNamed(wsg, "wsg_50_base_joint_gripper_left");
  const Joint& right = JointNamed(wsg, "wsg_50_base_joint_gripper_right");
  EXPECT_DOUBLE_EQ(left.fixed_value, -0.055);  // its lower limit: the upper one is nearly closed
  EXPECT_DOUBLE_EQ(right.fixed_value, 0.055);
  // The finger gap is the largest of the four limit combinations.
  auto gap = [&](double l_value, double r_value) {
    wsg.joints[wsg.FindJoint(left.name)].fixed_value = l_value;
    wsg.joints[wsg.FindJoint(right.name)].fixed_value = r_value;
    const auto X = wsg.LinkPoses(Eigen::VectorXd());
    return (X[wsg.FindLink("wsg_50_finger_left")].translation() -
            X[wsg.FindLink("wsg_50_finger_right")].translation())
        .norm();
  };
  const double chosen = gap(-0.055, 0.055);
  EXPECT_NEAR(chosen, 0.11, 1e-3);
  EXPECT_GT(chosen, gap(-0.0027, 0.055) + 0.05);
  EXPECT_GT(chosen, gap(-0.055, 0.0027) + 0.05);
  EXPECT_GT(chosen, gap(-0.0027, 0.0027) + 0.1);
  // The millimetre meshes are scaled to metres.
  const Link& finger = wsg.links[wsg.FindLink("wsg_50_finger_left")];
  ASSERT_TRUE(finger.shapes.at(0).mesh);
  EXPECT_LT(finger.shapes[0].mesh->bounds.sizes().maxCoeff(), 0.2);
}

TEST(PublishedRobots, PandaWithSrdfAndTipLink8) {
  SKIP_WITHOUT_PUBLISHED_ROBOTS();
  UrdfOptions options = Published();
  options.tip_link = "panda_link8";
  options.srdf_path = (kPanda / "srdf/panda.srdf").string();
  const auto l = Load(kPanda / "urdf/panda.urdf", options);
  ASSERT_TRUE(l->robot) << l->Dump();
  EXPECT_EQ(l->Errors(), 0u) << l->Dump();
  const RobotModel& panda = *l->robot;
  EXPECT_EQ(panda.dof(), 7u);
  const Joint& finger2 = JointNamed(panda, "panda_finger_joint2");
  EXPECT_EQ(finger2.mimic, panda.FindJoint("panda_finger_joint1"));
  EXPECT_DOUBLE_EQ(JointNamed(panda, "panda_finger_joint1").fixed_value, 0.04);
  EXPECT_EQ(panda.filtered_pairs.size(), 35u);
  ASSERT_FALSE(panda.named_states.empty());
  EXPECT_EQ(panda.named_states[0].name, "default");
  EXPECT_EQ(panda.named_states[0].values.size(), 8u);
  EXPECT_EQ(l->File(panda.filtered_pairs[0].span),
            (kPanda / "srdf/panda.srdf").lexically_normal().string());
  // STL meshes through package://example-robot-data.
  const Link& link0 = panda.links[panda.FindLink("panda_link0")];
  ASSERT_TRUE(link0.shapes.at(0).mesh);
}

TEST(PublishedRobots, PandaWithoutTipBranchesIntoTheFingers) {
  SKIP_WITHOUT_PUBLISHED_ROBOTS();
  const auto l = Load(kPanda / "urdf/panda.urdf", Published());
  EXPECT_FALSE(l->robot);
  const auto found = l->Of(Code::LR610);
  ASSERT_EQ(found.size(), 1u) << l->Dump();
  EXPECT_NE(found[0]->message.find("robot `panda` branches into several moving chains"),
            std::string::npos);
  EXPECT_NE(found[0]->notes.at(0).message.find("`panda_leftfinger` and `panda_rightfinger`"),
            std::string::npos)
      << found[0]->notes.at(0).message;
  EXPECT_NE(found[0]->help.value_or("").find("`tip panda_link8` or `tip panda_hand`"),
            std::string::npos)
      << found[0]->help.value_or("");
}

}  // namespace
}  // namespace lr::verification
