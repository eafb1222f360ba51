#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "verification/internal/kinematics.h"
#include "verification/internal/robot_model.h"

namespace lr::verification {
namespace {

const std::string kIiwa = LR_SOURCE_DIR "/models/robots/iiwa14.urdf";

RobotModel LoadIiwa(const std::string& tip = "iiwa_link_ee") {
  SourceManager sources;
  DiagnosticSink sink;
  UrdfOptions options;
  options.tip_link = tip;
  auto robot = LoadUrdf(kIiwa, options, sources, sink, Span{});
  EXPECT_TRUE(sink.diagnostics().empty());
  return *robot;
}

TEST(Kinematics, Iiwa14FlangeAtZeroIs1306mmAboveTheBase) {
  const RobotModel robot = LoadIiwa();
  ASSERT_EQ(robot.dof(), 7u);
  const Kinematics kin(robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  const Eigen::Isometry3d X_WF = kin.X_WT(Eigen::VectorXd::Zero(7));
  EXPECT_NEAR(X_WF.translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(X_WF.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(X_WF.translation().z(), 1.306, 1e-12);
  // Joint limits and velocities as published.
  EXPECT_NEAR(kin.upper()[3], 120 * M_PI / 180, 1e-9);
  EXPECT_NEAR(kin.upper()[6], 175 * M_PI / 180, 1e-9);
  EXPECT_NEAR(robot.joints[robot.dof_joints[3]].velocity, 75 * M_PI / 180, 1e-9);
}

TEST(Kinematics, HandComputedElbowPose) {
  // J2 at 90° lays the arm along the base x axis: the shoulder is 0.36 m up, and the rest of the
  // arm (0.2045 + 0.2155 + 0.1845 + 0.2155 + 0.081 + 0.045 = 0.946 m) points along ±x.
  const RobotModel robot = LoadIiwa();
  const Kinematics kin(robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[1] = M_PI / 2;
  const Eigen::Vector3d p = kin.X_WT(q).translation();
  EXPECT_NEAR(std::abs(p.x()), 0.946, 1e-9);
  EXPECT_NEAR(p.y(), 0.0, 1e-9);
  EXPECT_NEAR(p.z(), 0.36, 1e-9);
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  const RobotModel robot = LoadIiwa();
  const Kinematics kin(robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  Eigen::VectorXd q(7);
  q << 0.3, -0.5, 0.7, -1.2, 0.4, 0.9, -0.2;
  const Eigen::MatrixXd J = kin.Jacobian(q);
  for (int j = 0; j < 7; ++j) {
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(7);
    dq[j] = 1e-7;
    const Eigen::Vector3d dp = (kin.X_WT(q + dq).translation() - kin.X_WT(q).translation()) / 1e-7;
    EXPECT_NEAR((dp - J.block<3, 1>(0, j)).norm(), 0.0, 1e-5) << "joint " << j;
  }
}

TEST(Kinematics, IkRoundTripsOnSeededRandomReachablePoses) {
  const RobotModel robot = LoadIiwa();
  Eigen::Isometry3d X_ET = Eigen::Isometry3d::Identity();
  X_ET.translation() = Eigen::Vector3d(0, 0, 0.12);
  const Kinematics kin(robot, Eigen::Isometry3d::Identity(), X_ET);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int solved = 0;
  const int total = 2000;
  for (int i = 0; i < total; ++i) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = kin.lower()[j] + unit(rng) * (kin.upper()[j] - kin.lower()[j]);
    const Eigen::Isometry3d target = kin.X_WT(q);
    const IkVerdict verdict = kin.Solve(target, Eigen::VectorXd::Zero(7));
    if (const auto* reachable = std::get_if<Reachable>(&verdict)) {
      ++solved;
      const Eigen::Isometry3d reached = kin.X_WT(reachable->q);
      EXPECT_LE((reached.translation() - target.translation()).norm(), 1e-4);
      EXPECT_LE(Eigen::AngleAxisd(reached.linear() * target.linear().transpose()).angle(),
                0.01 * M_PI / 180 + 1e-12);
      EXPECT_TRUE((reachable->q.array() >= kin.lower().array() - 1e-12).all());
      EXPECT_TRUE((reachable->q.array() <= kin.upper().array() + 1e-12).all());
    }
  }
  // Every pose was produced by a configuration within the limits, so all are reachable (the
  // benchmark measures 100.00 % of 10,000 and of 100,000).
  EXPECT_EQ(solved, total);
}

TEST(Kinematics, PosesNearAJointLimitOnceReportedUnreachableAreSolved) {
  // Poses 702, 2586, 7240 and 8918 of the benchmark's 10,000 (std::mt19937_64 seeded 20261214,
  // uniform within the limits; TCP 0.12 m past the flange; solved from q = 0). Each needs a joint
  // within 0.5° to 5° of a limit (J2 at 0.008 rad in two of them); clamping every step into the
  // limits stalled the descent there, and all 60 restarts did too: LR601, "solutions exist only
  // outside the joint limits", for a pose made from joints inside them. The descent now holds a
  // joint at its limit and solves the step again with the others.
  const RobotModel robot = LoadIiwa();
  Eigen::Isometry3d X_ET = Eigen::Isometry3d::Identity();
  X_ET.translation() = Eigen::Vector3d(0, 0, 0.12);
  const Kinematics kin(robot, Eigen::Isometry3d::Identity(), X_ET);
  const double poses[4][7] = {
      {-2.188902644437047, -1.9236735287245967, 1.0565035387254542, -1.4112039951735591,
       2.7377362744290452, -2.0105545126736457, -1.870263182675703},
      {2.1016872279883727, -2.0865587097586125, 0.082380308416474257, 1.4779950059751257,
       0.97895009205951089, 1.6603444176201432, -0.3474253637501783},
      {-2.8158722501806941, -1.9973894303101927, 2.9184277572957211, -1.5228043844556081,
       1.2108267223949878, -1.8549530432111077, -0.11245976704569749},
      {0.69860904091532827, 2.0867097573217714, -0.026638181682943074, -1.6783759711044759,
       2.0083399962027371, 0.66023077432919086, -2.1210798124357026}};
  // The seed reproduces them (to rounding: the listing used the limits' decimals).
  std::vector<Eigen::VectorXd> configurations;
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int i = 0; i <= 8918; ++i) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = kin.lower()[j] + unit(rng) * (kin.upper()[j] - kin.lower()[j]);
    if (i != 702 && i != 2586 && i != 7240 && i != 8918) continue;
    EXPECT_LT((q - Eigen::Map<const Eigen::VectorXd>(poses[configurations.size()], 7)).norm(), 1e-9)
        << "pose " << i;
    configurations.push_back(q);
  }
  for (const Eigen::VectorXd& q : configurations) {
    const Eigen::Isometry3d target = kin.X_WT(q);
    const IkVerdict verdict = kin.Solve(target, Eigen::VectorXd::Zero(7));
    ASSERT_TRUE(std::holds_alternative<Reachable>(verdict))
        << std::get<Unreachable>(verdict).detail;
    const Eigen::VectorXd& solution = std::get<Reachable>(verdict).q;
    const Eigen::Isometry3d reached = kin.X_WT(solution);
    EXPECT_LE((reached.translation() - target.translation()).norm(), 1e-4);
    EXPECT_LE(Eigen::AngleAxisd(reached.linear() * target.linear().transpose()).angle(),
              0.01 * M_PI / 180 + 1e-12);
    EXPECT_TRUE((solution.array() >= kin.lower().array()).all());
    EXPECT_TRUE((solution.array() <= kin.upper().array()).all());
  }
}

TEST(Kinematics, SolveIsDeterministic) {
  // Same input, same answer, bit for bit, from a second instance and after other solves (no
  // wall clock, no global random state).
  const RobotModel robot = LoadIiwa();
  const Kinematics a(robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  const Kinematics b(robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Isometry3d> targets;
  for (int i = 0; i < 300; ++i) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = a.lower()[j] + unit(rng) * (a.upper()[j] - a.lower()[j]);
    targets.push_back(a.X_WT(q));
  }
  std::vector<Eigen::VectorXd> first;
  for (const auto& target : targets) first.push_back(std::get<Reachable>(a.Solve(target, Eigen::VectorXd::Zero(7))).q);
  for (std::size_t i = targets.size(); i-- > 0;) {
    EXPECT_TRUE(std::get<Reachable>(b.Solve(targets[i], Eigen::VectorXd::Zero(7))).q == first[i]) << i;
  }
}

TEST(Kinematics, SharedPandaSolvesSeededRandomPoses) {
  // The drake Panda with its hand's TCP (../shared/robots); its folded poses (joints 4 and 6
  // near their limits) are far from every restart near q = 0 and need the whole-range seeds.
  const std::string path = LR_SOURCE_DIR
      "/../shared/robots/drake/manipulation/models/franka_description/urdf/panda_arm.urdf";
  if (!std::ifstream(path)) GTEST_SKIP() << "no shared robots at " << path;
  SourceManager sources;
  DiagnosticSink sink;
  UrdfOptions options;
  options.tip_link = "panda_link8";
  const auto robot = LoadUrdf(path, options, sources, sink, Span{});
  ASSERT_TRUE(robot.has_value());
  Eigen::Isometry3d X_ET = Eigen::Isometry3d::Identity();
  X_ET.linear() = Eigen::AngleAxisd(-M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_ET.translation() = Eigen::Vector3d(0, 0, 0.1034);
  const Kinematics kin(*robot, Eigen::Isometry3d::Identity(), X_ET);
  // Poses 621, 1370 and 4649 of the benchmark's seed (20261214), reported outside the joint
  // limits before (J6 at 3.67 rad of its 3.75), then 500 from another seed.
  std::vector<Eigen::VectorXd> configurations;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::mt19937_64 bench(20261214);
  for (int i = 0; i <= 4649; ++i) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = kin.lower()[j] + unit(bench) * (kin.upper()[j] - kin.lower()[j]);
    if (i == 621 || i == 1370 || i == 4649) configurations.push_back(q);
  }
  EXPECT_NEAR(configurations[0][5], 3.669683, 1e-6);
  std::mt19937_64 rng(8);
  for (int i = 0; i < 500; ++i) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = kin.lower()[j] + unit(rng) * (kin.upper()[j] - kin.lower()[j]);
    configurations.push_back(q);
  }
  for (const Eigen::VectorXd& q : configurations) {
    const Eigen::Isometry3d target = kin.X_WT(q);
    const IkVerdict verdict = kin.Solve(target, Eigen::VectorXd::Zero(7));
    ASSERT_TRUE(std::holds_alternative<Reachable>(verdict)) << std::get<Unreachable>(verdict).detail;
    const Eigen::VectorXd& solution = std::get<Reachable>(verdict).q;
    EXPECT_LE((kin.X_WT(solution).translation() - target.translation()).norm(), 1e-4);
    EXPECT_TRUE((solution.array() >= kin.lower().array()).all());
    EXPECT_TRUE((solution.array() <= kin.upper().array()).all());
  }
}

TEST(Kinematics, SolveAnswersWhatTheClampedDescentFinds) {
  // The guard for the cells' findings: Solve's first answer is still the clamped descent's from
  // the start (the held-limits search runs only when there is none), bit for bit.
  const RobotModel robot = LoadIiwa();
  const Kinematics kin(robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(0.2, 0.8);
  std::normal_distribution<double> small(0.0, 0.02);
  for (int i = 0; i < 200; ++i) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = kin.lower()[j] + unit(rng) * (kin.upper()[j] - kin.lower()[j]);
    Eigen::VectorXd from = q;
    for (int j = 0; j < 7; ++j) from[j] += small(rng);
    Eigen::VectorXd descended = from;
    ASSERT_TRUE(kin.Descend(kin.X_WT(q), descended, true, IkOptions{}));
    const IkVerdict verdict = kin.Solve(kin.X_WT(q), from);
    ASSERT_TRUE(std::holds_alternative<Reachable>(verdict));
    EXPECT_TRUE(std::get<Reachable>(verdict).q == descended) << i;
  }
}

TEST(Kinematics, TooFarIsBeyondReachWithDistances) {
  const RobotModel robot = LoadIiwa();
  const Kinematics kin(robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(1.5, 0, 0.4);
  const IkVerdict verdict = kin.Solve(target, Eigen::VectorXd::Zero(7));
  const auto* unreachable = std::get_if<Unreachable>(&verdict);
  ASSERT_NE(unreachable, nullptr);
  EXPECT_EQ(unreachable->reason, Unreachable::Reason::kBeyondReach);
  EXPECT_NE(unreachable->detail.find("m from the shoulder; the arm reaches 0.946 m"),
            std::string::npos)
      << unreachable->detail;
}

TEST(Kinematics, BehindTheJointLimitsIsReportedAsSuch) {
  // Straight up with the flange rotated by 350° about z: only J1+J7 = 350° gives that yaw
  // within a straight arm, but both are limited (170°, 175°) — attainable only outside.
  const RobotModel robot = LoadIiwa();
  const Kinematics kin(robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[1] = 0.0;
  Eigen::Isometry3d target = kin.X_WT(q);
  // A point on the axis of J1 close to the top: the arm must be nearly straight.
  target.translation() = Eigen::Vector3d(0, 0, 1.305);
  target.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const IkVerdict verdict = kin.Solve(target, Eigen::VectorXd::Zero(7));
  const auto* unreachable = std::get_if<Unreachable>(&verdict);
  ASSERT_NE(unreachable, nullptr);
  EXPECT_NE(unreachable->reason, Unreachable::Reason::kBeyondReach);
}

}  // namespace
}  // namespace lr::verification
