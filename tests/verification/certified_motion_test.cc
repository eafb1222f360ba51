// Certified motions (`--motions certified`): conservative advancement on FCL distances finds what
// sampling at the resolution can miss, and agrees with sampling elsewhere; the motion bound it
// rests on is a bound; the detour search's skipping of states gives the answers of checking
// every state.
#include "verification/internal/certified_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>

#include "verification/internal/collision_distance.h"
#include "verification/internal/collision_world.h"
#include "verification/internal/kinematics.h"
#include "verification/internal/motion.h"
#include "verification/internal/robot_model.h"
#include "verification/internal/segment_sweep.h"

namespace lr::verification {
namespace {

namespace fs = std::filesystem;

// One joint about z turning a wand: a blade 0.5 m long (from 0.5 m to 1 m out along x), 0.5 mm
// thick across the sweep and 2 cm high.
constexpr char kWand[] = R"(<?xml version="1.0"?>
<robot name="wand">
  <link name="base"/>
  <link name="wand">
    <collision><origin xyz="0.75 0 0"/><geometry><box size="0.5 0.0005 0.02"/></geometry></collision>
  </link>
  <link name="tip"/>
  <joint name="turn" type="revolute">
    <parent link="base"/><child link="wand"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5707963" velocity="1" effort="1"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="wand"/><child link="tip"/><origin xyz="1 0 0"/>
  </joint>
</robot>
)";

// A planar two-link arm in the x-y plane: links of 0.5 m along x, joint limits 0..90°.
constexpr char kPlanarArm[] = R"(<?xml version="1.0"?>
<robot name="planar">
  <link name="base"/>
  <link name="upper">
    <collision><origin xyz="0.25 0 0"/><geometry><box size="0.5 0.04 0.04"/></geometry></collision>
  </link>
  <link name="fore">
    <collision><origin xyz="0.25 0 0"/><geometry><box size="0.5 0.04 0.04"/></geometry></collision>
  </link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5707963" velocity="1" effort="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/><origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5707963" velocity="1" effort="1"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="fore"/><child link="tip"/><origin xyz="0.5 0 0"/>
  </joint>
</robot>
)";

struct Robot {
  SourceManager sources;
  DiagnosticSink sink;
  std::optional<RobotModel> model;
  Robot(const std::string& urdf, const std::string& name) {
    const fs::path path = fs::temp_directory_path() / ("lr-certified-" + name + ".urdf");
    std::ofstream(path) << urdf;
    UrdfOptions options;
    options.tip_link = "tip";
    model = LoadUrdf(path.string(), options, sources, sink, Span{});
  }
};

WorldBody Box(const std::string& name, const Eigen::Vector3d& size, const Eigen::Isometry3d& X_WB) {
  WorldBody body;
  body.name = name;
  body.shape.kind = CollisionShape::Kind::kBox;
  body.shape.size = size;
  body.shape.X_LG = X_WB;
  return body;
}

Eigen::VectorXd Joints(std::initializer_list<double> values) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(values.size()));
  Eigen::Index j = 0;
  for (double v : values) q[j++] = v;
  return q;
}

// A uniform number in [0, 1) from the generator's bits, the same with every standard library.
double Unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1p-53; }

// A 1 mm plate stands across the wand's sweep, midway between two of the states the sampled
// check looks at: the wand is on one side of it at one sample and on the other at the next.
// Sampling at the default 2 mm finds nothing; certification finds the wand passing through it.
TEST(CertifiedMotion, FindsAThinPlateThatSamplingStepsOver) {
  Robot robot(kWand, "wand");
  ASSERT_TRUE(robot.model);
  const Kinematics kin(*robot.model, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  const Eigen::VectorXd q0 = Joints({0}), q1 = Joints({1.5707963});
  // Where the sampled check looks: as many steps as its motion bound asks for.
  double bound = 0;
  {
    const CollisionWorld empty(*robot.model, Eigen::Isometry3d::Identity(), nullptr,
                               robot.model->tip_link, {});
    bound = empty.SweepRadii()[0] * (q1 - q0).norm();
  }
  const auto steps = static_cast<std::size_t>(std::ceil(bound / 0.002));
  const double between =
      (static_cast<double>(steps / 2) + 0.5) / static_cast<double>(steps) * q1[0];
  // The plate: 1 mm thick across the sweep, from 0.92 m to 0.98 m out, at the angle between the
  // two samples. There the samples are 1.84 mm apart or more, and the wand and plate together
  // 1.5 mm thick: both samples stay more than 0.1 mm (the contact tolerance) clear of it.
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear() = Eigen::AngleAxisd(between, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WP.translation() = X_WP.linear() * Eigen::Vector3d(0.95, 0, 0);
  const CollisionWorld world(*robot.model, Eigen::Isometry3d::Identity(), nullptr,
                             robot.model->tip_link, {Box("plate", {0.06, 0.001, 0.05}, X_WP)});

  const MotionCheck sampled = CheckPtp(world, kin, q0, q1);
  EXPECT_EQ(sampled.verdict, MotionCheck::Verdict::kFree);
  EXPECT_EQ(sampled.samples, steps + 1);

  MotionOptions certified;
  certified.checking = MotionChecking::kCertified;
  const MotionCheck check = CheckPtp(world, kin, q0, q1, certified);
  ASSERT_EQ(check.verdict, MotionCheck::Verdict::kCollides);
  EXPECT_EQ(check.body_a, "wand");
  EXPECT_EQ(check.body_b, "plate");
  // It reports where the wand reaches the plate: at most the plate's half thickness and the
  // wand's before the angle between the samples.
  const double fraction_between = between / q1[0];
  EXPECT_LE(check.fraction, fraction_between);
  EXPECT_GT(check.fraction, fraction_between - 0.001 / 0.92 / q1[0]);
  // A state just past the reported fraction does collide: the finding is no artefact.
  const double t = check.fraction + 0.0002 / 0.95 / q1[0];
  EXPECT_TRUE(world.Check(q0 + t * (q1 - q0), false).in_collision);
}

// On a clear motion both ways say free; through an obstacle both name the same pair, and
// certification reports the contact no later than the first colliding sample and at most one
// sample before it. It measures far fewer configurations than sampling checks.
TEST(CertifiedMotion, AgreesWithSamplingOnClearAndCollidingMotions) {
  Robot robot(kPlanarArm, "planar");
  ASSERT_TRUE(robot.model);
  const Kinematics kin(*robot.model, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  MotionOptions certified;
  certified.checking = MotionChecking::kCertified;
  const double angle = M_PI / 4;
  const Eigen::Isometry3d at_post(
      Eigen::Translation3d(0.9 * std::cos(angle), 0.9 * std::sin(angle), 0));
  const Eigen::Isometry3d beyond_reach(Eigen::Translation3d(1.2, 0.6, 0));

  const CollisionWorld clear(*robot.model, Eigen::Isometry3d::Identity(), nullptr,
                             robot.model->tip_link, {Box("post", {0.04, 0.04, 0.2}, beyond_reach)});
  const Eigen::VectorXd q0 = Joints({0, 0}), q1 = Joints({M_PI / 2, 0.3});
  const MotionCheck sampled_clear = CheckPtp(clear, kin, q0, q1);
  const MotionCheck certified_clear = CheckPtp(clear, kin, q0, q1, certified);
  EXPECT_EQ(sampled_clear.verdict, MotionCheck::Verdict::kFree);
  EXPECT_EQ(certified_clear.verdict, MotionCheck::Verdict::kFree);
  EXPECT_LT(certified_clear.samples, sampled_clear.samples / 10);
  // The path is the sampled check's either way (a Cartesian speed's duration is measured on it).
  EXPECT_EQ(certified_clear.path, sampled_clear.path);

  const CollisionWorld blocked(*robot.model, Eigen::Isometry3d::Identity(), nullptr,
                               robot.model->tip_link, {Box("post", {0.04, 0.04, 0.2}, at_post)});
  const Eigen::VectorXd straight = Joints({M_PI / 2, 0});
  const MotionCheck sampled = CheckPtp(blocked, kin, q0, straight);
  const MotionCheck check = CheckPtp(blocked, kin, q0, straight, certified);
  ASSERT_EQ(sampled.verdict, MotionCheck::Verdict::kCollides);
  ASSERT_EQ(check.verdict, MotionCheck::Verdict::kCollides);
  EXPECT_EQ(check.body_a, sampled.body_a);
  EXPECT_EQ(check.body_b, sampled.body_b);
  const double step = 1.0 / static_cast<double>(sampled_clear.samples - 1);
  EXPECT_LE(check.fraction, sampled.fraction);
  EXPECT_GT(check.fraction, sampled.fraction - 2 * step);
  EXPECT_LT(check.samples, sampled.samples / 4);
}

// The iiwa with the parallel gripper, and a post.
struct Iiwa {
  SourceManager sources;
  DiagnosticSink sink;
  std::optional<RobotModel> arm, gripper;
  Iiwa() {
    UrdfOptions options;
    options.tip_link = "iiwa_link_ee";
    arm = LoadUrdf(LR_SOURCE_DIR "/models/robots/iiwa14.urdf", options, sources, sink, Span{});
    UrdfOptions tool_options;
    tool_options.chain = false;
    gripper = LoadUrdf(LR_SOURCE_DIR "/models/robots/parallel_gripper.urdf", tool_options, sources,
                       sink, Span{});
  }
  CollisionWorld World() const {
    return CollisionWorld(
        *arm, Eigen::Isometry3d::Identity(), &*gripper, arm->tip_link,
        {Box("post", {0.1, 0.1, 0.5}, Eigen::Isometry3d(Eigen::Translation3d(0.6, 0, 0.25)))});
  }
};

// A LIN certified along its steps agrees with the sampled LIN: the same configurations reached,
// free; and a detour planned with certified motions is certified free on every segment.
TEST(CertifiedMotion, LinesAndDetoursAreCertifiedToo) {
  Iiwa iiwa;
  ASSERT_TRUE(iiwa.arm && iiwa.gripper);
  const CollisionWorld world = iiwa.World();
  Eigen::Isometry3d X_ET = Eigen::Isometry3d::Identity();
  X_ET.translation() = Eigen::Vector3d(0, 0, 0.12);
  const Kinematics kin(*iiwa.arm, Eigen::Isometry3d::Identity(), X_ET);
  MotionOptions certified;
  certified.checking = MotionChecking::kCertified;
  const Eigen::VectorXd q0 = Joints({-0.6, 0.5, 0, -1.2, 0, 1.2, 0});
  Eigen::Isometry3d target = kin.X_WT(q0);
  target.translation() += Eigen::Vector3d(-0.1, -0.05, 0.05);
  const MotionCheck sampled_line = CheckLin(world, kin, q0, target);
  const MotionCheck certified_line = CheckLin(world, kin, q0, target, certified);
  ASSERT_EQ(sampled_line.verdict, MotionCheck::Verdict::kFree) << sampled_line.detail;
  EXPECT_EQ(certified_line.verdict, MotionCheck::Verdict::kFree) << certified_line.detail;
  EXPECT_EQ(certified_line.q_end, sampled_line.q_end);
  EXPECT_LT(certified_line.samples, sampled_line.samples);

  Robot robot(kPlanarArm, "planar-detour");
  ASSERT_TRUE(robot.model);
  const Kinematics planar(*robot.model, Eigen::Isometry3d::Identity(),
                          Eigen::Isometry3d::Identity());
  const double angle = M_PI / 4;
  const CollisionWorld cell(*robot.model, Eigen::Isometry3d::Identity(), nullptr,
                            robot.model->tip_link,
                            {Box("post", {0.04, 0.04, 0.2},
                                 Eigen::Isometry3d(Eigen::Translation3d(
                                     0.9 * std::cos(angle), 0.9 * std::sin(angle), 0)))});
  PlanOptions plan;
  plan.checking = MotionChecking::kCertified;
  const Eigen::VectorXd a = Joints({0, 0}), b = Joints({1.5707, 0});
  ASSERT_EQ(CheckPtp(cell, planar, a, b, certified).verdict, MotionCheck::Verdict::kCollides);
  const auto detour = PlanDetour(cell, planar, a, b, plan);
  ASSERT_TRUE(detour.has_value());
  ASSERT_GE(detour->waypoints.size(), 3u);
  for (std::size_t i = 0; i + 1 < detour->waypoints.size(); ++i) {
    EXPECT_EQ(
        CheckPtp(cell, planar, detour->waypoints[i], detour->waypoints[i + 1], certified).verdict,
        MotionCheck::Verdict::kFree)
        << "segment " << i;
  }
}

// The iiwa with the parallel gripper beside a post: on seeded random segments no pair's
// distance changes by more than its Bound, self-collision pairs included.
TEST(CertifiedMotion, TheMotionBoundBoundsEveryPairsDistance) {
  Iiwa iiwa;
  ASSERT_TRUE(iiwa.arm && iiwa.gripper);
  const CollisionWorld world = iiwa.World();
  const Kinematics kin(*iiwa.arm, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  const PairDistances pairs(world, *iiwa.arm, false);
  ASSERT_GT(pairs.size(), 40u);
  std::mt19937_64 rng(16);
  auto random_q = [&] {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j)
      q[j] = kin.lower()[j] + Unit(rng) * (kin.upper()[j] - kin.lower()[j]);
    return q;
  };
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::VectorXd q0 = random_q();
    const Eigen::VectorXd q1 = q0 + 0.2 * (random_q() - q0);
    pairs.Place(q0);
    std::vector<double> before(pairs.size());
    for (std::size_t p = 0; p < pairs.size(); ++p) before[p] = pairs.Distance(p);
    pairs.Place(q1);
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const double after = pairs.Distance(p);
      if (before[p] <= 0 || after <= 0) continue;  // touching: no distance to compare
      EXPECT_LE(std::abs(after - before[p]), pairs.Bound(p, q1 - q0) + 2 * kDistanceAccuracy)
          << pairs.body_a(p) << " with " << pairs.body_b(p) << ", trial " << trial;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
}

// The detour search's motion validity: skipping the states that distances prove free gives,
// on every segment, the answer of checking each state with Free.
TEST(CertifiedMotion, SegmentSweepAnswersAsCheckingEveryState) {
  Robot robot(kPlanarArm, "planar-sweep");
  ASSERT_TRUE(robot.model);
  const Kinematics kin(*robot.model, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  const CollisionWorld world(
      *robot.model, Eigen::Isometry3d::Identity(), nullptr, robot.model->tip_link,
      {Box("post", {0.04, 0.04, 0.2}, Eigen::Isometry3d(Eigen::Translation3d(0.6, 0.6, 0))),
       Box("wall", {0.3, 0.02, 0.2}, Eigen::Isometry3d(Eigen::Translation3d(0.3, 0.9, 0)))});
  SegmentSweep sweep(world, *robot.model);
  std::mt19937_64 rng(7);
  int free_segments = 0, blocked_segments = 0;
  std::size_t inner_states = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::VectorXd q0 = Joints({Unit(rng) * 1.5707963, Unit(rng) * 1.5707963});
    const Eigen::VectorXd q1 = Joints({Unit(rng) * 1.5707963, Unit(rng) * 1.5707963});
    const auto n = static_cast<unsigned>(2 + rng() % 400);
    inner_states += n - 1;
    bool every_state = true;
    for (unsigned i = 1; i < n && every_state; ++i) {
      every_state = world.Free(SegmentSweep::Interpolate(q0, q1, i, n));
    }
    EXPECT_EQ(sweep.InnerStatesFree(q0, q1, n), every_state) << "trial " << trial;
    ++(every_state ? free_segments : blocked_segments);
  }
  // Both kinds of segment were asked about, and most states were never checked one by one.
  EXPECT_GT(free_segments, 50);
  EXPECT_GT(blocked_segments, 50);
  EXPECT_LT(sweep.checks(), inner_states / 4);
}

}  // namespace
}  // namespace lr::verification
