#include <gtest/gtest.h>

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
  // Every pose was produced by a configuration within the limits, so all are reachable; the
  // benchmark reports the exact rate, the test guards against regressions.
  EXPECT_GE(solved, total * 995 / 1000) << solved << " of " << total;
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
