// The closed-form IK of 6R arms with a spherical wrist (verification/internal/ik_closed_form.h):
// the subproblems, structure detection on URDFs (positive and negative, any mounting), every
// branch re-checked by FK on seeded random configurations, each of the three shoulder structures
// on synthetic chains, and agreement with the numerical search Kinematics::Solve falls back to.
#include <gtest/gtest.h>

#include <random>

#include "verification/internal/ik_closed_form.h"
#include "verification/internal/kinematics.h"
#include "verification/internal/robot_model.h"

namespace lr::verification {
namespace {

const std::string kRobots = LR_SOURCE_DIR "/tests/verification/robots/";

RobotModel Load(const std::string& file, const std::string& tip) {
  SourceManager sources;
  DiagnosticSink sink;
  UrdfOptions options;
  options.tip_link = tip;
  auto robot = LoadUrdf(kRobots + file, options, sources, sink, Span{});
  EXPECT_TRUE(robot.has_value()) << file;
  EXPECT_TRUE(sink.diagnostics().empty()) << file;
  return *robot;
}

Eigen::Isometry3d Tcp() {
  Eigen::Isometry3d X_ET = Eigen::Isometry3d::Identity();
  X_ET.translation() = Eigen::Vector3d(0.01, -0.02, 0.12);
  X_ET.linear() = RotationFromRpy(0.1, -0.2, 0.3);
  return X_ET;
}

Eigen::Isometry3d Mounting() {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.4, -0.3, 0.8);
  X_WB.linear() = RotationFromRpy(M_PI, 0.3, -0.7);  // hanging, tilted
  return X_WB;
}

double PositionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
double AngleError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle();
}

Eigen::VectorXd Random(const Kinematics& kin, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q(static_cast<Eigen::Index>(kin.dof()));
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    q[j] = kin.lower()[j] + unit(rng) * (kin.upper()[j] - kin.lower()[j]);
  }
  return q;
}

// The same angle up to whole turns.
double TurnGap(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

TEST(IkSubproblems, EachOneInvertsItsRotations) {
  using namespace ik_detail;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto vector = [&] { return Eigen::Vector3d(unit(rng), unit(rng), unit(rng)); };
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d w1 = vector().normalized(), w2 = vector().normalized();
    const Eigen::Vector3d r = vector(), p = vector();
    const double t1 = 3 * unit(rng), t2 = 3 * unit(rng);
    // 1: one rotation.
    const Eigen::Vector3d q1 = Twist(w1, r, t1) * p;
    EXPECT_NEAR(TurnGap(RotationTaking(w1, r, p, q1), t1), 0, 1e-9);
    // 2: two rotations about axes through r; one of the answers is (t1, t2).
    const Eigen::Vector3d q2 = Twist(w1, r, t1) * (Twist(w2, r, t2) * p);
    std::array<std::array<double, 2>, 2> pairs;
    const int n2 = TwoRotationsTaking(w1, w2, r, p, q2, pairs);
    ASSERT_GE(n2, 1);
    bool hit = false;
    for (int k = 0; k < n2; ++k) {
      EXPECT_LT((Twist(w1, r, pairs[k][0]) * (Twist(w2, r, pairs[k][1]) * p) - q2).norm(), 1e-9);
      hit = hit || (TurnGap(pairs[k][0], t1) < 1e-7 && TurnGap(pairs[k][1], t2) < 1e-7);
    }
    EXPECT_TRUE(hit) << i;
    // 3: a rotation at a distance.
    const Eigen::Vector3d x = vector();
    const double delta = (Twist(w1, r, t1) * p - x).norm();
    std::array<double, 2> angles;
    const int n3 = RotationAtDistance(w1, r, p, x, delta, angles);
    ASSERT_GE(n3, 1);
    hit = false;
    for (int k = 0; k < n3; ++k) {
      EXPECT_NEAR((Twist(w1, r, angles[k]) * p - x).norm(), delta, 1e-9);
      hit = hit || TurnGap(angles[k], t1) < 1e-7;
    }
    EXPECT_TRUE(hit) << i;
  }
}

TEST(IkClosedForm, DetectsTheSphericalWristOfTheUr5LikeArmOnAnyMounting) {
  const RobotModel robot = Load("ur5_spherical_wrist.urdf", "tool0");
  ASSERT_EQ(robot.dof(), 6u);
  for (const Eigen::Isometry3d& X_WB : {Eigen::Isometry3d(Eigen::Isometry3d::Identity()), Mounting()}) {
    const Kinematics kin(robot, X_WB, Tcp());
    ASSERT_NE(kin.closed_form(), nullptr);
    EXPECT_EQ(kin.closed_form()->arm(), SphericalWristIk::Arm::kAxes23Parallel);
    // The wrist centre at q = 0: the UR5's DH offsets a2 + a3 along x, d4 along -y, d1 up.
    const Eigen::Vector3d expected = X_WB * Eigen::Vector3d(-0.425 - 0.39225, -0.10915, 0.089159);
    EXPECT_LT((kin.closed_form()->wrist_centre() - expected).norm(), 1e-9);
  }
}

TEST(IkClosedForm, ChainsWithoutTheStructureAreSolvedNumerically) {
  // The real UR5: axes 4 and 6 cross axis 5 d5 = 94.65 mm apart, so the wrist is not spherical.
  const RobotModel ur5 = Load("ur5.urdf", "tool0");
  EXPECT_EQ(Kinematics(ur5, Eigen::Isometry3d::Identity(), Tcp()).closed_form(), nullptr);
  // Seven joints (the iiwa).
  SourceManager sources;
  DiagnosticSink sink;
  UrdfOptions options;
  options.tip_link = "iiwa_link_ee";
  const auto iiwa =
      LoadUrdf(LR_SOURCE_DIR "/models/robots/iiwa14.urdf", options, sources, sink, Span{});
  ASSERT_TRUE(iiwa.has_value());
  EXPECT_EQ(Kinematics(*iiwa, Eigen::Isometry3d::Identity(), Tcp()).closed_form(), nullptr);
  // The spherical-wrist arm with its TCP on the forearm: three degrees of freedom move it.
  const RobotModel arm = Load("ur5_spherical_wrist.urdf", "tool0");
  EXPECT_EQ(Kinematics(arm, Eigen::Isometry3d::Identity(), Tcp(), arm.FindLink("forearm_link"))
                .closed_form(),
            nullptr);
  // Synthetic chains: a wrist whose axis 6 misses the centre by 1 mm, and a wrist with axes 5
  // and 6 parallel.
  ScrewChain chain;
  chain.axis = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(),
                Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX()};
  chain.point = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0.4, 0, 0.3),
                 Eigen::Vector3d(0.8, 0, 0.3), Eigen::Vector3d(0.8, 0, 0.3),
                 Eigen::Vector3d(0.8, 0, 0.3)};
  EXPECT_TRUE(SphericalWristIk::Detect(chain).has_value());
  ScrewChain missed = chain;
  missed.point[5] = Eigen::Vector3d(0.8, 0.001, 0.3);
  EXPECT_FALSE(SphericalWristIk::Detect(missed).has_value());
  ScrewChain parallel = chain;
  parallel.axis[5] = Eigen::Vector3d::UnitY();
  EXPECT_FALSE(SphericalWristIk::Detect(parallel).has_value());
  // Axes 2 and 3 meet but the wrist centre lies on axis 3 (which then cannot move it), and
  // neither axes 1–2 meet nor 2–3 are parallel: no structure.
  ScrewChain on_axis3;
  on_axis3.axis = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(),
                   Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()};
  on_axis3.point = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0, 0.4),
                    Eigen::Vector3d(0.1, 0, 0.4), Eigen::Vector3d(0.5, 0, 0.4),
                    Eigen::Vector3d(0.5, 0, 0.4), Eigen::Vector3d(0.5, 0, 0.4)};
  EXPECT_FALSE(SphericalWristIk::Detect(on_axis3).has_value());
}

TEST(IkClosedForm, EveryBranchIsCheckedByFkAndTheGeneratingConfigurationIsOneOfThem) {
  const RobotModel robot = Load("ur5_spherical_wrist.urdf", "tool0");
  const Kinematics kin(robot, Mounting(), Tcp());
  ASSERT_NE(kin.closed_form(), nullptr);
  std::mt19937_64 rng(20261217);
  int branches = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::VectorXd q = Random(kin, rng);
    const Eigen::Isometry3d target = kin.X_WT(q);
    std::array<SphericalWristIk::Vector6d, 8> solutions;
    const int count = kin.closed_form()->Solve(target, solutions);
    ASSERT_GE(count, 1) << i;
    bool generating = false;
    for (int b = 0; b < count; ++b) {
      const Eigen::VectorXd s = solutions[b];
      const Eigen::Isometry3d reached = kin.X_WT(s);
      EXPECT_LT(PositionError(reached, target), 1e-9) << i << " branch " << b;
      EXPECT_LT(AngleError(reached, target), 1e-9) << i << " branch " << b;
      double gap = 0;
      for (int j = 0; j < 6; ++j) gap = std::max(gap, TurnGap(s[j], q[j]));
      generating = generating || gap < 1e-6;
    }
    EXPECT_TRUE(generating) << i;
    branches += count;
  }
  // A random pose of this arm has all eight (two shoulders × two elbows × two wrists).
  EXPECT_EQ(branches, 8 * 2000);
}

// FK of a screw chain, for the synthetic structures.
Eigen::Isometry3d ScrewFk(const ScrewChain& chain, const Eigen::VectorXd& q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (std::size_t k = 0; k < chain.axis.size(); ++k) {
    X = X * ik_detail::Twist(chain.axis[k], chain.point[k], q[static_cast<Eigen::Index>(k)]);
  }
  return X * chain.M;
}

TEST(IkClosedForm, EachShoulderStructureSolvesSeededRandomPoses) {
  // PUMA-like (axes 1 and 2 meet), one whose axes 2 and 3 meet (joint 1 offset), and a
  // KUKA-KR-like arm with a shoulder offset (axes 2 and 3 parallel, axis 1 apart from them).
  ScrewChain puma;
  puma.axis = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(),
               Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX()};
  puma.point = {Eigen::Vector3d(0, 0, 0.6), Eigen::Vector3d(0, 0.15, 0.6),
                Eigen::Vector3d(0.43, 0.15, 0.6), Eigen::Vector3d(0.43, 0.15, 0.58),
                Eigen::Vector3d(0.86, 0.15, 0.58), Eigen::Vector3d(0.86, 0.15, 0.58)};
  puma.point[3] = Eigen::Vector3d(0.86, 0.15, 0.58);
  puma.M = Eigen::Isometry3d::Identity();
  puma.M.translation() = Eigen::Vector3d(0.96, 0.15, 0.58);
  ScrewChain meet23;
  meet23.axis = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(),
                 Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()};
  meet23.point = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0, 0.4),
                  Eigen::Vector3d(0.1, 0, 0.4), Eigen::Vector3d(0.5, 0, 0.55),
                  Eigen::Vector3d(0.5, 0, 0.55), Eigen::Vector3d(0.5, 0, 0.55)};
  meet23.M = Eigen::Isometry3d::Identity();
  meet23.M.translation() = Eigen::Vector3d(0.5, 0, 0.3);
  meet23.M.linear() = RotationFromRpy(0.2, 0.1, -0.4);
  ScrewChain kuka;
  kuka.axis = {-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(),
               -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitX()};
  kuka.point = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.025, 0, 0.4),
                Eigen::Vector3d(0.48, 0, 0.4), Eigen::Vector3d(0.9, 0, 0.435),
                Eigen::Vector3d(0.9, 0, 0.435), Eigen::Vector3d(0.9, 0, 0.435)};
  kuka.M = Eigen::Isometry3d::Identity();
  kuka.M.translation() = Eigen::Vector3d(0.98, 0, 0.435);
  const std::array<std::pair<ScrewChain, SphericalWristIk::Arm>, 3> cases = {
      std::pair{puma, SphericalWristIk::Arm::kAxes12Meet},
      std::pair{meet23, SphericalWristIk::Arm::kAxes23Meet},
      std::pair{kuka, SphericalWristIk::Arm::kAxes23Parallel}};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (const auto& [chain, arm] : cases) {
    // The PUMA's axes 2 and 3 are parallel too; parallel is tried first.
    const auto ik = SphericalWristIk::Detect(chain);
    ASSERT_TRUE(ik.has_value());
    if (&chain != &cases[0].first) {
      EXPECT_EQ(ik->arm(), arm);
    }
    for (int i = 0; i < 500; ++i) {
      Eigen::VectorXd q(6);
      for (int j = 0; j < 6; ++j) q[j] = angle(rng);
      const Eigen::Isometry3d target = ScrewFk(chain, q);
      std::array<SphericalWristIk::Vector6d, 8> solutions;
      const int count = ik->Solve(target, solutions);
      bool generating = false;
      for (int b = 0; b < count; ++b) {
        const Eigen::VectorXd s = solutions[b];
        EXPECT_LT(PositionError(ScrewFk(chain, s), target), 1e-9);
        EXPECT_LT(AngleError(ScrewFk(chain, s), target), 1e-9);
        double gap = 0;
        for (int j = 0; j < 6; ++j) gap = std::max(gap, TurnGap(s[j], q[j]));
        generating = generating || gap < 1e-6;
      }
      EXPECT_TRUE(generating) << static_cast<int>(arm) << " pose " << i;
    }
  }
  // A PUMA without the shoulder's parallel axes falls to the meeting axes 1 and 2.
  ScrewChain puma_tilted = puma;
  puma_tilted.axis[2] = Eigen::Vector3d(0, 1, 0.2).normalized();
  const auto tilted = SphericalWristIk::Detect(puma_tilted);
  ASSERT_TRUE(tilted.has_value());
  EXPECT_EQ(tilted->arm(), SphericalWristIk::Arm::kAxes12Meet);
  for (int i = 0; i < 200; ++i) {
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) q[j] = angle(rng);
    const Eigen::Isometry3d target = ScrewFk(puma_tilted, q);
    std::array<SphericalWristIk::Vector6d, 8> solutions;
    const int count = tilted->Solve(target, solutions);
    ASSERT_GE(count, 1);
    for (int b = 0; b < count; ++b) {
      EXPECT_LT(PositionError(ScrewFk(puma_tilted, solutions[b]), target), 1e-9);
    }
  }
}

TEST(IkClosedForm, SolveTakesTheNearestBranchAndAgreesWithTheNumericalSearch) {
  const RobotModel robot = Load("ur5_spherical_wrist.urdf", "tool0");
  const Kinematics kin(robot, Mounting(), Tcp());
  IkOptions numerical;
  numerical.closed_form = false;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> small(0.0, 0.05);
  int agreed = 0;
  const int total = 1000;
  for (int i = 0; i < total; ++i) {
    Eigen::VectorXd q = Random(kin, rng);
    // Away from the elbow and wrist singularities (q3, q5 near 0 or π), where the 0.1 mm
    // tolerance lets the search's answers wander by whole milliradians along near-self-motions.
    while (std::abs(std::sin(q[2])) < 0.15 || std::abs(std::sin(q[4])) < 0.15) q = Random(kin, rng);
    const Eigen::Isometry3d target = kin.X_WT(q);
    // From near the generating configuration, both find it.
    Eigen::VectorXd from = q;
    for (Eigen::Index j = 0; j < from.size(); ++j) from[j] += small(rng);
    from = from.cwiseMax(kin.lower()).cwiseMin(kin.upper());
    const IkVerdict closed = kin.Solve(target, from);
    const IkVerdict searched = kin.Solve(target, from, {}, nullptr, numerical);
    ASSERT_TRUE(std::holds_alternative<Reachable>(closed)) << i;
    const Eigen::VectorXd& qc = std::get<Reachable>(closed).q;
    EXPECT_LE(PositionError(kin.X_WT(qc), target), 1e-9);
    EXPECT_LE(AngleError(kin.X_WT(qc), target), 1e-9);
    EXPECT_TRUE((qc.array() >= kin.lower().array()).all() && (qc.array() <= kin.upper().array()).all());
    if (const auto* s = std::get_if<Reachable>(&searched)) {
      EXPECT_LE(PositionError(kin.X_WT(s->q), target), 1e-4);
      // The closed form is never farther from `from` than what the search found (it sees
      // every branch) unless the search's answer is nearer a limit.
      double gap = 0;
      for (Eigen::Index j = 0; j < 6; ++j) gap = std::max(gap, TurnGap(s->q[j], qc[j]));
      // The same branch (Solve may take another turn of a joint near ±2π). The search stops
      // within the 0.1 mm tolerance, so its answer may differ by a few milliradians.
      if (gap < 1e-2) {
        ++agreed;
      } else {
        const double margin_s = std::min((s->q - kin.lower()).minCoeff(), (kin.upper() - s->q).minCoeff());
        EXPECT_TRUE((qc - from).norm() <= (s->q - from).norm() + 1e-2 ||
                    margin_s < 5 * M_PI / 180)
            << i;
      }
    }
  }
  // Near the generating configuration both answer it, but for the 5 % or so where it has a
  // joint within 5° of ±2π: there Solve takes the joint's other turn, 5° from its limits (the
  // search, which moves locally, cannot), as checked above.
  EXPECT_GE(agreed, total * 90 / 100) << agreed;
}

TEST(IkClosedForm, SolveOnSeededRandomPosesAllSolvedAndDeterministic) {
  const RobotModel robot = Load("ur5_spherical_wrist.urdf", "tool0");
  const Kinematics kin(robot, Mounting(), Tcp());
  const Kinematics again(robot, Mounting(), Tcp());
  std::mt19937_64 rng(20261214);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Isometry3d target = kin.X_WT(Random(kin, rng));
    const IkVerdict verdict = kin.Solve(target, Eigen::VectorXd::Zero(6));
    ASSERT_TRUE(std::holds_alternative<Reachable>(verdict)) << i;
    const Eigen::VectorXd& q = std::get<Reachable>(verdict).q;
    EXPECT_LE(PositionError(kin.X_WT(q), target), 1e-4);
    EXPECT_LE(AngleError(kin.X_WT(q), target), 0.01 * M_PI / 180);
    // Same input, same answer, bit for bit, from another instance too.
    const IkVerdict other = again.Solve(target, Eigen::VectorXd::Zero(6));
    ASSERT_TRUE(std::holds_alternative<Reachable>(other));
    EXPECT_TRUE(std::get<Reachable>(other).q == q) << i;
  }
}

TEST(IkClosedForm, AcceptSkipsRejectedBranchesAndUnreachableStaysExplained) {
  const RobotModel robot = Load("ur5_spherical_wrist.urdf", "tool0");
  const Kinematics kin(robot, Eigen::Isometry3d::Identity(), Tcp());
  Eigen::VectorXd q(6);
  q << 0.3, -1.2, 1.4, -0.8, 1.1, 0.4;
  const Eigen::Isometry3d target = kin.X_WT(q);
  const IkVerdict nearest = kin.Solve(target, q);
  ASSERT_TRUE(std::holds_alternative<Reachable>(nearest));
  EXPECT_LT((std::get<Reachable>(nearest).q - q).norm(), 1e-9);
  // Reject the elbow of the generating configuration: another branch, accepted.
  bool accepted = false;
  const auto other_elbow = [&](const Eigen::VectorXd& s) { return std::abs(s[2] - q[2]) > 0.1; };
  const IkVerdict other = kin.Solve(target, q, other_elbow, &accepted);
  ASSERT_TRUE(std::holds_alternative<Reachable>(other));
  EXPECT_TRUE(accepted);
  EXPECT_GT(std::abs(std::get<Reachable>(other).q[2] - q[2]), 0.1);
  EXPECT_LE(PositionError(kin.X_WT(std::get<Reachable>(other).q), target), 1e-9);
  // Reject everything: a solution still, not accepted.
  const IkVerdict none = kin.Solve(target, q, [](const Eigen::VectorXd&) { return false; },
                                   &accepted);
  ASSERT_TRUE(std::holds_alternative<Reachable>(none));
  EXPECT_FALSE(accepted);
  // Beyond reach: the numerical search's explanation.
  Eigen::Isometry3d far = target;
  far.translation() = Eigen::Vector3d(2.0, 0, 0.3);
  const IkVerdict beyond = kin.Solve(far, q);
  ASSERT_TRUE(std::holds_alternative<Unreachable>(beyond));
  EXPECT_EQ(std::get<Unreachable>(beyond).reason, Unreachable::Reason::kBeyondReach);
}

}  // namespace
}  // namespace lr::verification
