// The self-collision sampler and the collision matrix (`lightrocks robot acm`): a URDF whose
// answer is known by construction, and the published Panda and iiwa descriptions.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "verification/collision_matrix.h"
#include "verification/internal/robot_model.h"
#include "verification/internal/self_collision_sampler.h"
#include "tests/missing_tool.h"

namespace lr::verification {
namespace {

namespace fs = std::filesystem;

const std::string kRobots = LR_SOURCE_DIR "/../shared/robots";

std::string JointXml(const std::string& name, const std::string& type, const std::string& child,
                     const std::string& limits, const std::string& axis = "0 0 1",
                     const std::string& origin = "0 0 0", const std::string& extra = "") {
  return "  <joint name=\"" + name + "\" type=\"" + type +
         "\"><parent link=\"base\"/><child link=\"" + child + "\"/><origin xyz=\"" + origin +
         "\"/><axis xyz=\"" + axis + "\"/><limit " + limits + " velocity=\"1\" effort=\"1\"/>" +
         extra + "</joint>\n";
}

std::string LinkXml(const std::string& name, const std::string& geometry, const std::string& at) {
  return "  <link name=\"" + name + "\"><collision><origin xyz=\"" + at + "\"/><geometry>" +
         geometry + "</geometry></collision></link>\n";
}

// Every link is a child of `base` (which has geometry, so no two children are adjacent):
//  - `left` and `right`: spheres on the axis of their revolute joints, 0.05 m apart with radii
//    0.1 m: they overlap in every configuration (Always);
//  - `far`: 5 m away from everything (Never);
//  - `swing` sweeps [0.5, 3] rad at radius 0.5 m and meets `post` at 1.5 rad (checked);
//  - `touch_a`/`touch_b` overlap by 0.05 mm, within the contact tolerance (Never);
//    `press_a`/`press_b` by 0.5 mm (Always);
//  - `finger_r` mimics `finger_l` with multiplier -1: the fingers overlap while the opening is
//    below 0.00995 m of its 0.1 m range (about 10 %, and at zero: Default);
//  - `cap` is fixed to `left` (one rigid body: Adjacent, never sampled).
std::string TinyUrdf() {
  const std::string box = "<box size=\"0.1 0.1 0.1\"/>";
  const std::string unit = "<box size=\"1 1 1\"/>";
  const std::string finger = "<box size=\"0.02 0.02 0.02\"/>";
  const std::string still = "lower=\"0\" upper=\"0\"";
  std::string urdf = "<?xml version=\"1.0\"?>\n<robot name=\"tiny\">\n";
  urdf += LinkXml("base", box, "0 0 0");
  urdf += LinkXml("left", "<sphere radius=\"0.1\"/>", "0 0 0.5");
  urdf += LinkXml("right", "<sphere radius=\"0.1\"/>", "0 0 0.55");
  urdf += LinkXml("far", box, "5 0 0");
  urdf += LinkXml("swing", box, "0.5 0 1");
  urdf += LinkXml(
      "post", box,
      std::to_string(0.5 * std::cos(1.5)) + " " + std::to_string(0.5 * std::sin(1.5)) + " 1");
  urdf += LinkXml("touch_a", unit, "10 0 0");
  urdf += LinkXml("touch_b", unit, "10.99995 0 0");
  urdf += LinkXml("press_a", unit, "20 0 0");
  urdf += LinkXml("press_b", unit, "20.9995 0 0");
  urdf += LinkXml("finger_l", finger, "0 0 0");
  urdf += LinkXml("finger_r", finger, "0 0 0");
  urdf += LinkXml("cap", "<sphere radius=\"0.1\"/>", "0 0 0.5");
  urdf += JointXml("j_left", "revolute", "left", "lower=\"-3\" upper=\"3\"");
  urdf += JointXml("j_right", "revolute", "right", "lower=\"-3\" upper=\"3\"");
  urdf += JointXml("j_far", "prismatic", "far", "lower=\"0\" upper=\"0.1\"", "1 0 0");
  urdf += JointXml("j_swing", "revolute", "swing", "lower=\"0.5\" upper=\"3\"");
  urdf += JointXml("j_post", "prismatic", "post", still);
  urdf += JointXml("j_touch_a", "prismatic", "touch_a", still, "1 0 0");
  urdf += JointXml("j_touch_b", "prismatic", "touch_b", still, "1 0 0");
  urdf += JointXml("j_press_a", "prismatic", "press_a", still, "1 0 0");
  urdf += JointXml("j_press_b", "prismatic", "press_b", still, "1 0 0");
  urdf += JointXml("j_finger_l", "prismatic", "finger_l", "lower=\"0\" upper=\"0.1\"", "0 1 0",
                   "0 0 3");
  urdf += JointXml("j_finger_r", "prismatic", "finger_r", "lower=\"-0.1\" upper=\"0\"", "0 1 0",
                   "0 0 3", "<mimic joint=\"j_finger_l\" multiplier=\"-1\"/>");
  urdf +=
      "  <joint name=\"j_cap\" type=\"fixed\"><parent link=\"left\"/><child "
      "link=\"cap\"/></joint>\n";
  urdf += "</robot>\n";
  return urdf;
}

struct Loaded {
  SourceManager sources;
  DiagnosticSink sink;
  std::optional<RobotModel> robot;
  Loaded(const std::string& path, std::vector<std::pair<std::string, std::string>> packages = {}) {
    UrdfOptions options;
    options.chain = false;
    options.packages = std::move(packages);
    robot = LoadUrdf(path, options, sources, sink, Span{});
  }
};

std::string WriteTiny(const std::string& name) {
  const fs::path path = fs::temp_directory_path() / ("lr-acm-" + name + ".urdf");
  std::ofstream(path) << TinyUrdf();
  return path.string();
}

std::map<std::pair<std::string, std::string>, ClassifiedPair> ByPair(const CollisionMatrix& m) {
  std::map<std::pair<std::string, std::string>, ClassifiedPair> out;
  for (const ClassifiedPair& pair : m.pairs) out[{pair.link_a, pair.link_b}] = pair;
  return out;
}

TEST(SelfCollision, TinyRobotIsClassifiedAsConstructed) {
  Loaded tiny(WriteTiny("classified"));
  ASSERT_TRUE(tiny.robot) << tiny.sink.diagnostics().size();
  const SelfCollisionSampler sampler(*tiny.robot);
  // Ten moving joints; the mimic joint follows and is not sampled.
  EXPECT_EQ(sampler.sampled_joints().size(), 10u);
  const CollisionMatrix matrix = ClassifyPairs(sampler, 2000, 1);
  auto pairs = ByPair(matrix);
  EXPECT_EQ(matrix.links_with_geometry, 13u);
  EXPECT_EQ(matrix.pairs.size(), 13u * 12 / 2);
  EXPECT_EQ(matrix.sampled_pairs, 13u * 12 / 2 - 12 - 1);  // `base`-child and `left`-`cap`
  auto reason = [&](const std::string& a, const std::string& b) {
    const auto it = pairs.find({std::min(a, b), std::max(a, b)});
    return it == pairs.end() ? PairReason::kChecked : it->second.reason;
  };
  EXPECT_EQ(reason("base", "left"), PairReason::kAdjacent);
  EXPECT_EQ(reason("base", "finger_r"), PairReason::kAdjacent);
  EXPECT_EQ(reason("cap", "left"), PairReason::kAdjacent);  // one rigid body
  EXPECT_EQ(reason("left", "right"), PairReason::kAlways);
  EXPECT_EQ(reason("cap", "right"), PairReason::kAlways);
  EXPECT_EQ(reason("far", "left"), PairReason::kNever);
  EXPECT_EQ(reason("far", "swing"), PairReason::kNever);
  EXPECT_EQ(reason("post", "swing"), PairReason::kChecked);
  EXPECT_EQ(reason("touch_a", "touch_b"), PairReason::kNever);
  EXPECT_EQ(reason("press_a", "press_b"), PairReason::kAlways);
  EXPECT_EQ(reason("finger_l", "finger_r"), PairReason::kDefault);
  // `swing` sweeps 2.5 rad and meets `post` over about 0.4 rad of it.
  const std::size_t swing = pairs.at({"post", "swing"}).collisions;
  EXPECT_GT(swing, 2000u * 10 / 100);
  EXPECT_LT(swing, 2000u * 30 / 100);
  EXPECT_EQ(pairs.at({"left", "right"}).collisions, 2000u);
  for (std::size_t p = 1; p < matrix.pairs.size(); ++p) {
    EXPECT_LT(std::tie(matrix.pairs[p - 1].link_a, matrix.pairs[p - 1].link_b),
              std::tie(matrix.pairs[p].link_a, matrix.pairs[p].link_b));
    EXPECT_LT(matrix.pairs[p].link_a, matrix.pairs[p].link_b);
  }
}

TEST(SelfCollision, MimicJointsFollowTheirLeader) {
  Loaded tiny(WriteTiny("mimic"));
  ASSERT_TRUE(tiny.robot);
  const SelfCollisionSampler sampler(*tiny.robot);
  // Overlap while 2 v < 0.02 m - 0.1 mm: 9.95 % of the leader's 0.1 m.
  const double rate = sampler.PairCollisionRate("finger_l", "finger_r", 4000, 3);
  EXPECT_GT(rate, 0.085);
  EXPECT_LT(rate, 0.115);
  EXPECT_EQ(sampler.PairCollisionRate("left", "right"), 1.0);
  EXPECT_EQ(sampler.PairCollisionRate("far", "right"), 0.0);
  EXPECT_THROW(sampler.PairCollisionRate("left", "nowhere"), std::invalid_argument);
}

TEST(SelfCollision, ConfigurationsDependOnlyOnSeedAndIndex) {
  Loaded tiny(WriteTiny("seeded"));
  ASSERT_TRUE(tiny.robot);
  const SelfCollisionSampler one(*tiny.robot, nullptr, -1, Eigen::Isometry3d::Identity(), 1);
  const SelfCollisionSampler two(*tiny.robot, nullptr, -1, Eigen::Isometry3d::Identity(), 2);
  EXPECT_EQ(one.Sample(501, 7), two.Sample(501, 7));
  EXPECT_EQ(one.Configuration(7, 42), two.Configuration(7, 42));
  EXPECT_NE(one.Configuration(7, 42), one.Configuration(8, 42));
  EXPECT_NE(one.Configuration(7, 42), one.Configuration(7, 43));
  const std::vector<int>& joints = one.sampled_joints();
  ASSERT_EQ(joints.size(), 10u);
  for (int j : joints) EXPECT_NE(tiny.robot->joints[j].name, "j_finger_r");  // the mimic joint
  for (std::size_t i = 0; i < 200; ++i) {
    const std::vector<double> q = one.Configuration(1, i);
    ASSERT_EQ(q.size(), joints.size());
    for (std::size_t k = 0; k < q.size(); ++k) {
      EXPECT_GE(q[k], tiny.robot->joints[joints[k]].lower);
      EXPECT_LE(q[k], tiny.robot->joints[joints[k]].upper);
    }
  }
  // mt19937_64 is specified to the bit and the mapping to [lower, upper) is ours: the draws of
  // (seed 1, sample 0) are the same on every platform; a change here changes every SRDF.
  const std::vector<double> q = one.Configuration(1, 0);
  const double draws[] = {0.44149167444625148, 0.32840228721762499, 0.74444132216996051};
  for (std::size_t k = 0; k < 3; ++k) {
    const Joint& joint = tiny.robot->joints[joints[k]];
    EXPECT_DOUBLE_EQ(q[k], joint.lower + draws[k] * (joint.upper - joint.lower)) << joint.name;
  }
}

TEST(SelfCollision, IiwaSpheresWristLinks5And7CollideAlways) {
  const std::string path = kRobots +
                           "/drake/manipulation/models/iiwa_description/urdf/"
                           "iiwa14_spheres_collision.urdf";
  if (!fs::exists(path)) LR_MISSING_TOOL() << "the shared robot descriptions are absent: " << path;
  SourceManager sources;
  DiagnosticSink sink;
  CollisionMatrixOptions options;
  options.robot_urdf = path;
  options.packages = {{"drake", kRobots + "/drake"}};
  const auto start = std::chrono::steady_clock::now();
  const std::optional<CollisionMatrix> matrix = ComputeCollisionMatrix(options, sources, sink);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(matrix) << sink.diagnostics().size();
  std::printf("iiwa14 spheres: %zu samples of %zu pairs in %.2f s\n", matrix->samples,
              matrix->sampled_pairs, seconds);
  auto pairs = ByPair(*matrix);
  EXPECT_EQ(pairs.at({"iiwa_link_5", "iiwa_link_6"}).reason, PairReason::kAdjacent);
  EXPECT_EQ(pairs.at({"iiwa_link_6", "iiwa_link_7"}).reason, PairReason::kAdjacent);
  EXPECT_EQ(pairs.at({"iiwa_link_5", "iiwa_link_7"}).reason, PairReason::kAlways);
  EXPECT_EQ(pairs.at({"iiwa_link_5", "iiwa_link_7"}).collisions, matrix->samples);
}

// `<disable_collisions>` of an SRDF: (link1, link2) sorted -> reason.
std::map<std::pair<std::string, std::string>, std::string> SrdfPairs(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string srdf = text.str();
  const std::regex element(
      "<disable_collisions\\s+link1=\"([^\"]+)\"\\s+link2=\"([^\"]+)\"\\s+reason=\"([^\"]+)\"");
  std::map<std::pair<std::string, std::string>, std::string> out;
  for (auto it = std::sregex_iterator(srdf.begin(), srdf.end(), element);
       it != std::sregex_iterator(); ++it) {
    std::string a = (*it)[1], b = (*it)[2];
    if (b < a) std::swap(a, b);
    out[{a, b}] = (*it)[3];
  }
  return out;
}

TEST(SelfCollision, PandaAgreesWithItsPublishedSrdf) {
  const std::string root = kRobots + "/example-robot-data/robots/panda_description";
  if (!fs::exists(root + "/urdf/panda.urdf")) {
    LR_MISSING_TOOL() << "the shared robot descriptions are absent: " << root;
  }
  SourceManager sources;
  DiagnosticSink sink;
  CollisionMatrixOptions options;
  options.robot_urdf = root + "/urdf/panda.urdf";
  options.packages = {{"example-robot-data", kRobots + "/example-robot-data"}};
  const auto start = std::chrono::steady_clock::now();
  const std::optional<CollisionMatrix> matrix = ComputeCollisionMatrix(options, sources, sink);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(matrix) << sink.diagnostics().size();
  const auto ours = ByPair(*matrix);
  const auto theirs = SrdfPairs(root + "/srdf/panda.srdf");
  ASSERT_FALSE(theirs.empty());
  std::size_t adjacent = 0, adjacent_agree = 0, never = 0, never_agree = 0;
  for (const auto& [pair, reason] : theirs) {
    const auto it = ours.find(pair);
    const PairReason our = it == ours.end() ? PairReason::kChecked : it->second.reason;
    if (reason == "Adjacent") {
      ++adjacent;
      if (our == PairReason::kAdjacent) {
        ++adjacent_agree;
      } else {
        ADD_FAILURE() << pair.first << "-" << pair.second << " is Adjacent in the SRDF";
      }
    } else if (reason == "Never") {
      ++never;
      if (our == PairReason::kNever || our == PairReason::kAdjacent ||
          our == PairReason::kDefault) {
        ++never_agree;
      } else {
        std::printf("  SRDF Never, ours %s: %s-%s (%zu of %zu samples collide)\n",
                    our == PairReason::kAlways ? "Always" : "checked", pair.first.c_str(),
                    pair.second.c_str(), it->second.collisions, matrix->samples);
      }
    }
  }
  std::size_t disabled = 0;
  for (const ClassifiedPair& pair : matrix->pairs) disabled += pair.reason != PairReason::kChecked;
  std::printf(
      "panda: Adjacent %zu/%zu, Never %zu/%zu (ours Never, Adjacent or Default); "
      "%zu of %zu pairs disabled; %zu samples of %zu pairs in %.2f s\n",
      adjacent_agree, adjacent, never_agree, never, disabled, matrix->pairs.size(), matrix->samples,
      matrix->sampled_pairs, seconds);
  EXPECT_EQ(adjacent_agree, adjacent);
  EXPECT_GE(never_agree * 10, never * 9);
}

}  // namespace
}  // namespace lr::verification
