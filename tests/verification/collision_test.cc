#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "verification/internal/collision_world.h"
#include "verification/internal/kinematics.h"
#include "verification/internal/motion.h"
#include "verification/internal/robot_model.h"

namespace lr::verification {
namespace {

namespace fs = std::filesystem;

// A planar two-link arm in the x-y plane: links of 0.5 m along x, joint limits 0..90°.
std::string PlanarArm(const std::string& first_limit = "lower=\"0\" upper=\"1.5707963\"") {
  return R"(<?xml version="1.0"?>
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
    <limit )" + first_limit + R"( velocity="1" effort="1"/>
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
}

struct Fixture {
  SourceManager sources;
  DiagnosticSink sink;
  std::optional<RobotModel> robot;
  explicit Fixture(const std::string& urdf, const std::string& name = "planar.urdf") {
    const fs::path path = fs::temp_directory_path() / ("lr-verify-" + name);
    std::ofstream(path) << urdf;
    UrdfOptions options;
    options.tip_link = "tip";
    robot = LoadUrdf(path.string(), options, sources, sink, Span{});
  }
};

WorldBody Box(const std::string& name, Eigen::Vector3d size, Eigen::Vector3d at) {
  WorldBody body;
  body.name = name;
  body.shape.kind = CollisionShape::Kind::kBox;
  body.shape.size = size;
  body.shape.X_LG.translation() = at;
  return body;
}

TEST(Collision, NamesTheCollidingPairAndTheClearance) {
  Fixture f(PlanarArm());
  ASSERT_TRUE(f.robot);
  CollisionWorld world(*f.robot, Eigen::Isometry3d::Identity(), nullptr, f.robot->tip_link,
                       {Box("block", {0.1, 0.1, 0.1}, {0.75, 0.0, 0.0}),
                        Box("far", {0.1, 0.1, 0.1}, {0.0, 0.8, 0.0})});
  Eigen::VectorXd q = Eigen::VectorXd::Zero(2);
  const StateCheck hit = world.Check(q, true);
  EXPECT_TRUE(hit.in_collision);
  EXPECT_EQ(hit.body_a, "fore");
  EXPECT_EQ(hit.body_b, "block");
  // Bent by 90° at the shoulder the arm points along y: the forearm tip stops short of `far`?
  q << M_PI / 2, 0;
  const StateCheck free = world.Check(q, true);
  EXPECT_TRUE(free.in_collision);  // the upper arm (0..0.5 along y) reaches `far` at 0.75..0.85
  q << 0.3, 1.2;
  const StateCheck clear = world.Check(q, true);
  EXPECT_FALSE(clear.in_collision);
  EXPECT_GT(clear.clearance, 0.0);
  EXPECT_FALSE(clear.closest_a.empty());
}

TEST(Motion, PtpClipsAnObstacleAtAKnownFraction) {
  Fixture f(PlanarArm());
  ASSERT_TRUE(f.robot);
  // A post on the circle of radius 0.9 at 45°: the straight arm sweeping from 0° to 90° meets
  // it just before half-way.
  const double angle = M_PI / 4;
  CollisionWorld world(*f.robot, Eigen::Isometry3d::Identity(), nullptr, f.robot->tip_link,
                       {Box("post", {0.04, 0.04, 0.2}, {0.9 * std::cos(angle), 0.9 * std::sin(angle), 0})});
  const Kinematics kin(*f.robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(2), q1(2);
  q1 << M_PI / 2, 0;
  const MotionCheck check = CheckPtp(world, kin, q0, q1);
  ASSERT_EQ(check.verdict, MotionCheck::Verdict::kCollides);
  EXPECT_EQ(check.body_b, "post");
  EXPECT_GT(check.fraction, 0.44);
  EXPECT_LT(check.fraction, 0.50);
  // Resolution bound: the tip moves 1 m * 90° = 1.57 m; at 2 mm per check at least 785 checks
  // would be needed for the whole path, and the check stopped near half-way.
  EXPECT_GT(check.samples, 300u);
}

TEST(Motion, DetourAroundAnObstacleIsFoundAndCollisionFree) {
  Fixture f(PlanarArm());
  ASSERT_TRUE(f.robot);
  // The same post; folding the elbow passes it.
  const double angle = M_PI / 4;
  CollisionWorld world(*f.robot, Eigen::Isometry3d::Identity(), nullptr, f.robot->tip_link,
                       {Box("post", {0.04, 0.04, 0.2}, {0.9 * std::cos(angle), 0.9 * std::sin(angle), 0})});
  const Kinematics kin(*f.robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(2), q1(2);
  q1 << 1.5707, 0;
  const auto detour = PlanDetour(world, kin, q0, q1);
  ASSERT_TRUE(detour.has_value());
  const std::vector<Eigen::VectorXd>& waypoints = detour->waypoints;
  ASSERT_GE(waypoints.size(), 3u);
  EXPECT_EQ(waypoints.front(), q0);
  EXPECT_EQ(waypoints.back(), q1);
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    EXPECT_EQ(CheckPtp(world, kin, waypoints[i], waypoints[i + 1]).verdict,
              MotionCheck::Verdict::kFree)
        << "segment " << i;
  }
}

// A detour is seeded from its own query: asked again after other queries it is the same path,
// and the bound counts iterations, so exactly as many as the search took find that path again.
TEST(Motion, DetourDependsOnlyOnItsQuery) {
  Fixture f(PlanarArm());
  ASSERT_TRUE(f.robot);
  const double angle = M_PI / 4;
  CollisionWorld world(*f.robot, Eigen::Isometry3d::Identity(), nullptr, f.robot->tip_link,
                       {Box("post", {0.04, 0.04, 0.2}, {0.9 * std::cos(angle), 0.9 * std::sin(angle), 0})});
  const Kinematics kin(*f.robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(2), q1(2);
  q1 << 1.5707, 0;
  const auto first = PlanDetour(world, kin, q0, q1);
  ASSERT_TRUE(first.has_value());
  // Other queries in between: the way back, the same ends in another context, other ends.
  PlanOptions other_context;
  other_context.context = 7;
  Eigen::VectorXd q2(2);
  q2 << 1.2, 0.3;
  ASSERT_TRUE(PlanDetour(world, kin, q1, q0).has_value());
  ASSERT_TRUE(PlanDetour(world, kin, q0, q1, other_context).has_value());
  PlanDetour(world, kin, q2, q0);
  const auto again = PlanDetour(world, kin, q0, q1);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->iterations, first->iterations);
  EXPECT_EQ(again->waypoints, first->waypoints);

  ASSERT_GT(first->iterations, 1u);
  PlanOptions exact;
  exact.max_iterations = first->iterations;
  const auto bounded = PlanDetour(world, kin, q0, q1, exact);
  ASSERT_TRUE(bounded.has_value());
  EXPECT_EQ(bounded->waypoints, first->waypoints);
  PlanOptions fewer;
  fewer.max_iterations = first->iterations - 1;
  EXPECT_FALSE(PlanDetour(world, kin, q0, q1, fewer).has_value());
}

// The seed is a hash of the query's content: the ends and the context, each value exactly.
TEST(Motion, DetourSeedIsAHashOfTheQuery) {
  Eigen::VectorXd a(2), b(2), c(2);
  a << 0.0, 1.0;
  b << -0.0, 1.0;  // the same configuration
  c << 0.0, std::nextafter(1.0, 2.0);
  EXPECT_EQ(DetourSeed(a, c, 0), DetourSeed(b, c, 0));
  EXPECT_NE(DetourSeed(a, c, 0), DetourSeed(c, a, 0));
  EXPECT_NE(DetourSeed(a, a, 0), DetourSeed(a, c, 0));
  EXPECT_NE(DetourSeed(a, c, 0), DetourSeed(a, c, 1));
  EXPECT_NE(ContentHash().Add("ab").Add("c").value(), ContentHash().Add("a").Add("bc").value());
}

TEST(Motion, NoDetourWhenTheGoalIsWalledOff) {
  Fixture f(PlanarArm());
  ASSERT_TRUE(f.robot);
  // A ring of posts around the reachable quarter disc at 45°, close to the base: nothing passes.
  std::vector<WorldBody> bodies;
  for (int k = 0; k < 12; ++k) {
    const double r = 0.2 + 0.08 * k;
    bodies.push_back(Box("wall" + std::to_string(k), {0.09, 0.09, 0.2},
                         {r * std::cos(M_PI / 4), r * std::sin(M_PI / 4), 0}));
  }
  CollisionWorld world(*f.robot, Eigen::Isometry3d::Identity(), nullptr, f.robot->tip_link,
                       std::move(bodies));
  const Kinematics kin(*f.robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  Eigen::VectorXd q0(2), q1(2);
  q0 << 0.1, 0.1;
  q1 << 1.45, 0.1;
  EXPECT_FALSE(world.Check(q0, false).in_collision);
  EXPECT_FALSE(world.Check(q1, false).in_collision);
  PlanOptions few;
  few.max_iterations = 2000;
  EXPECT_FALSE(PlanDetour(world, kin, q0, q1, few).has_value());
}

TEST(Kinematics, SolutionsOnlyOutsideTheLimitsAreReportedAsSuch) {
  Fixture f(PlanarArm());
  ASSERT_TRUE(f.robot);
  const Kinematics kin(*f.robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  // (0.6, -0.5) needs a negative shoulder angle for both elbow solutions.
  Eigen::VectorXd q(2);
  q << -0.9, 0.8;
  const Eigen::Isometry3d target = kin.X_WT(q);
  IkOptions position_only;
  const IkVerdict verdict = kin.Solve(target, Eigen::VectorXd::Zero(2), {}, nullptr, position_only);
  const auto* unreachable = std::get_if<Unreachable>(&verdict);
  ASSERT_NE(unreachable, nullptr);
  EXPECT_EQ(unreachable->reason, Unreachable::Reason::kJointLimits);
  EXPECT_NE(unreachable->detail.find("`shoulder`"), std::string::npos) << unreachable->detail;
}

TEST(Urdf, EveryDefectIsLR610AtItsLine) {
  // Missing <limit> on a moving joint.
  {
    std::string urdf = PlanarArm();
    const auto at = urdf.find("<limit");
    urdf.erase(at, urdf.find("/>", at) + 2 - at);
    Fixture f(urdf, "nolimit.urdf");
    EXPECT_FALSE(f.robot);
    ASSERT_EQ(f.sink.diagnostics().size(), 1u);
    EXPECT_EQ(f.sink.diagnostics()[0].code, Code::LR610);
    EXPECT_NE(f.sink.diagnostics()[0].message.find("`shoulder`"), std::string::npos);
    EXPECT_EQ(f.sources.file(f.sink.diagnostics()[0].span.file)
                  .Locate(f.sink.diagnostics()[0].span.begin)
                  .line,
              11u);
  }
  // A capsule, which urdfdom drops.
  {
    std::string urdf = PlanarArm();
    urdf.replace(urdf.find("<box size=\"0.5 0.04 0.04\"/>"), 27, "<capsule radius=\"0.02\" length=\"0.5\"/>");
    Fixture f(urdf, "capsule.urdf");
    EXPECT_FALSE(f.robot);
    ASSERT_EQ(f.sink.diagnostics().size(), 1u);
    EXPECT_NE(f.sink.diagnostics()[0].message.find("`<capsule>`"), std::string::npos);
  }
  // A mesh that does not exist, and one that escapes the allowed folders.
  {
    std::string urdf = PlanarArm();
    urdf.replace(urdf.find("<box size=\"0.5 0.04 0.04\"/>"), 27, "<mesh filename=\"missing.stl\"/>");
    Fixture f(urdf, "mesh.urdf");
    EXPECT_FALSE(f.robot);
    ASSERT_EQ(f.sink.diagnostics().size(), 1u);
    EXPECT_NE(f.sink.diagnostics()[0].message.find("cannot be found"), std::string::npos);
  }
  {
    std::string urdf = PlanarArm();
    urdf.replace(urdf.find("<box size=\"0.5 0.04 0.04\"/>"), 27, "<mesh filename=\"/etc/hostname\"/>");
    Fixture f(urdf, "escape.urdf");
    EXPECT_FALSE(f.robot);
    ASSERT_EQ(f.sink.diagnostics().size(), 1u);
    EXPECT_NE(f.sink.diagnostics()[0].message.find("outside"), std::string::npos);
  }
  // Not XML at all.
  {
    Fixture f("<robot name=\"x\"><link", "broken.urdf");
    EXPECT_FALSE(f.robot);
    ASSERT_EQ(f.sink.diagnostics().size(), 1u);
    EXPECT_EQ(f.sink.diagnostics()[0].code, Code::LR610);
  }
}

TEST(Urdf, StlMeshesLoadIntoTheCollisionWorld) {
  // An ASCII STL tetrahedron next to the URDF.
  const fs::path dir = fs::temp_directory_path();
  std::ofstream(dir / "lr-tetra.stl") << R"(solid t
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0.1 0 0
  vertex 0 0.1 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 0 0 0.1
  vertex 0.1 0 0
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0.1 0
  vertex 0 0 0.1
 endloop
endfacet
facet normal 1 1 1
 outer loop
  vertex 0.1 0 0
  vertex 0 0 0.1
  vertex 0 0.1 0
 endloop
endfacet
endsolid t
)";
  std::string urdf = PlanarArm();
  urdf.replace(urdf.find("<box size=\"0.5 0.04 0.04\"/>"), 27, "<mesh filename=\"lr-tetra.stl\"/>");
  Fixture f(urdf, "tetra.urdf");
  ASSERT_TRUE(f.robot) << (f.sink.diagnostics().empty() ? "" : f.sink.diagnostics()[0].message);
  // The tetrahedron sits at x 0.25..0.35 on the upper arm: a box across its bottom face
  // collides (a mesh is its surface: a box wholly inside would not).
  CollisionWorld world(*f.robot, Eigen::Isometry3d::Identity(), nullptr, f.robot->tip_link,
                       {Box("cube", {0.02, 0.02, 0.02}, {0.28, 0.03, 0.0})});
  Eigen::VectorXd q(2);
  q << 0, 1.5;  // forearm folded away
  EXPECT_TRUE(world.Check(q, false).in_collision);
}

}  // namespace
}  // namespace lr::verification

namespace lr::verification {
namespace {

TEST(Motion, SingularLinSaysWhichRuleFiredWithValueAndThreshold) {
  Fixture f(PlanarArm());
  ASSERT_TRUE(f.robot);
  CollisionWorld world(*f.robot, Eigen::Isometry3d::Identity(), nullptr, f.robot->tip_link, {});
  const Kinematics kin(*f.robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  Eigen::VectorXd q0(2), q1(2);
  q0 << 0.3, 0.6;
  q1 << 0.4, 0.5;
  // A threshold above every singular value of this arm's Jacobian: the singularity rule fires at
  // the first step, and the finding names it with both numbers.
  MotionOptions options;
  options.min_singular_value = 100;
  const MotionCheck check = CheckLin(world, kin, q0, kin.X_WT(q1), options);
  ASSERT_EQ(check.verdict, MotionCheck::Verdict::kSingular) << check.detail;
  EXPECT_NE(check.detail.find("smallest singular value of the Jacobian is"), std::string::npos)
      << check.detail;
  EXPECT_NE(check.detail.find("below the threshold 1e+02"), std::string::npos) << check.detail;
}

}  // namespace
}  // namespace lr::verification

namespace lr::verification {
namespace {

// A planar arm of three links (0.5 m, 0.5 m, 0.1 m) turning about z, each joint by up to half a
// turn either way: it holds any position and heading in its plane.
std::string ThreeLinkPlanarArm() {
  std::string urdf = R"(<?xml version="1.0"?>
<robot name="planar3">
  <link name="base"/><link name="tip"/>
)";
  // Each link a bar in its own layer, so that the folded arm does not collide with itself.
  const char* links[][3] = {{"upper", "0.25 0 0", "0.5"}, {"fore", "0.25 0 0.05", "0.5"},
                            {"hand", "0.05 0 0.1", "0.1"}};
  for (const auto& l : links) {
    urdf += std::string("  <link name=\"") + l[0] + "\"><collision><origin xyz=\"" + l[1] +
            "\"/><geometry><box size=\"" + l[2] + " 0.02 0.02\"/></geometry></collision></link>\n";
  }
  const char* joints[][4] = {{"shoulder", "base", "upper", "0 0 0"},
                             {"elbow", "upper", "fore", "0.5 0 0"},
                             {"wrist", "fore", "hand", "0.5 0 0"}};
  for (const auto& j : joints) {
    urdf += std::string("  <joint name=\"") + j[0] + "\" type=\"revolute\"><parent link=\"" + j[1] +
            "\"/><child link=\"" + j[2] + "\"/><origin xyz=\"" + j[3] +
            "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-3.14159\" upper=\"3.14159\" velocity=\"1\" "
            "effort=\"1\"/></joint>\n";
  }
  urdf += R"(  <joint name="flange" type="fixed"><parent link="hand"/><child link="tip"/><origin xyz="0.1 0 0"/></joint>
</robot>
)";
  return urdf;
}

TEST(Motion, LinPastTheShoulderAxisSaysTheJointsJumpWithValueAndThreshold) {
  Fixture f(ThreeLinkPlanarArm(), "planar3.urdf");
  ASSERT_TRUE(f.robot);
  CollisionWorld world(*f.robot, Eigen::Isometry3d::Identity(), nullptr, f.robot->tip_link, {});
  const Kinematics kin(*f.robot, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  // The tool points along y and the wrist passes 20 mm from the shoulder axis: the shoulder must
  // turn half a turn while the TCP moves a centimetre, far more than the line's steps allow; the
  // Jacobian is still regular there.
  Eigen::Isometry3d start(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  Eigen::Isometry3d end = start;
  start.translation() = Eigen::Vector3d(-0.2, 0.12, 0);
  end.translation() = Eigen::Vector3d(0.2, 0.12, 0);
  Eigen::VectorXd seed(3);
  seed << 1.0, 2.5, 0.0;
  const IkVerdict at_start = kin.Solve(start, seed);
  ASSERT_TRUE(std::holds_alternative<Reachable>(at_start));
  const Eigen::VectorXd q0 = std::get<Reachable>(at_start).q;
  ASSERT_LT((kin.X_WT(q0).translation() - start.translation()).norm(), IkOptions{}.position_tolerance);
  const MotionCheck check = CheckLin(world, kin, q0, end);
  ASSERT_EQ(check.verdict, MotionCheck::Verdict::kSingular) << check.detail;
  EXPECT_NE(check.detail.find("the joints jump at"), std::string::npos) << check.detail;
  EXPECT_NE(check.detail.find("`shoulder` turns"), std::string::npos) << check.detail;
  EXPECT_NE(check.detail.find("where 16.0 mm is the most (8 steps of the 2.0 mm resolution)"),
            std::string::npos)
      << check.detail;
  EXPECT_GT(check.fraction, 0.2);
  EXPECT_LT(check.fraction, 0.5);
}

}  // namespace
}  // namespace lr::verification
