// The prefiltered collision checks (bounding volumes first, clearance asked only of the pairs
// that can still be nearest) against every pair through FCL, on seeded random configurations:
// the verdicts, the pairs they name and the penetration depths are identical, clearances agree to
// 1e-9 m and name the same pair. On the shipped iiwa with the parallel gripper among boxes,
// cylinders and spheres (with an object lying about, then held, then with contacts allowed), and
// on the published iiwa with the WSG-50's meshes and the example-robot-data Panda's STL meshes
// (../shared/robots; skipped without it).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "pipeline/check.h"
#include "sim/program_cell.h"
#include "tests/missing_tool.h"
#include "verification/internal/collision_world.h"
#include "verification/internal/kinematics.h"
#include "verification/internal/workcell_world.h"
#include "verification/kinematic_cell.h"
#include "verification/verify.h"

namespace lr::verification {
namespace {

namespace fs = std::filesystem;

const std::string kRobots = LR_SOURCE_DIR "/../shared/robots";
const std::string kFixtures = LR_SOURCE_DIR "/tests/verification/real_robots";

WorldBody Body(const std::string& name, CollisionShape::Kind kind, const Eigen::Vector3d& at,
               double size, bool movable = false) {
  WorldBody body;
  body.name = name;
  body.movable = movable;
  body.shape.kind = kind;
  body.shape.size = Eigen::Vector3d::Constant(size);
  body.shape.radius = 0.5 * size;
  body.shape.length = 2 * size;
  body.shape.X_LG.translation() = at;
  body.shape.X_LG.rotate(Eigen::AngleAxisd(0.3 * at.x() + 0.2, Eigen::Vector3d(1, 2, 3).normalized()));
  return body;
}

std::vector<Eigen::VectorXd> RandomStates(const RobotModel& robot, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Eigen::VectorXd> states;
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(robot.dof()));
    for (std::size_t j = 0; j < robot.dof(); ++j) {
      const Joint& joint = robot.joints[robot.dof_joints[j]];
      const double lower = std::isfinite(joint.lower) ? joint.lower : -M_PI;
      const double upper = std::isfinite(joint.upper) ? joint.upper : M_PI;
      q[static_cast<Eigen::Index>(j)] = lower + unit(rng) * (upper - lower);
    }
    states.push_back(q);
  }
  return states;
}

// How many of each outcome the comparison saw, so that a test can insist it saw every kind.
struct Seen {
  int colliding = 0, free = 0, self = 0, clearances = 0;
};

void ExpectSame(const StateCheck& reference, const StateCheck& filtered, bool with_clearance,
                const std::string& where) {
  SCOPED_TRACE(where);
  EXPECT_EQ(filtered.in_collision, reference.in_collision);
  EXPECT_EQ(filtered.body_a, reference.body_a);
  EXPECT_EQ(filtered.body_b, reference.body_b);
  EXPECT_EQ(filtered.self_collision, reference.self_collision);
  EXPECT_EQ(filtered.penetration, reference.penetration);
  if (!with_clearance) return;
  if (std::isfinite(reference.clearance)) {
    EXPECT_NEAR(filtered.clearance, reference.clearance, 1e-9);
  } else {
    EXPECT_EQ(filtered.clearance, reference.clearance);
  }
  EXPECT_EQ(filtered.closest_a, reference.closest_a);
  EXPECT_EQ(filtered.closest_b, reference.closest_b);
}

// Each state through both paths of the same world: the first collision (with and without the
// allowed contacts), Free, and with `clearance_every` > 0 every so many states the clearance.
Seen Compare(CollisionWorld& world, const std::vector<Eigen::VectorXd>& states,
             int clearance_every) {
  Seen seen;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const Eigen::VectorXd& q = states[i];
    const std::string where = "state " + std::to_string(i);
    for (const bool allow_contacts : {false, true}) {
      world.set_prefilter(false);
      const StateCheck reference = world.Check(q, false, allow_contacts);
      world.set_prefilter(true);
      ExpectSame(reference, world.Check(q, false, allow_contacts), false,
                 where + (allow_contacts ? ", contacts allowed" : ""));
      if (!allow_contacts) {
        EXPECT_EQ(world.Free(q), !reference.in_collision) << where;
        seen.colliding += reference.in_collision;
        seen.free += !reference.in_collision;
        seen.self += reference.self_collision;
      }
    }
    if (clearance_every > 0 && i % static_cast<std::size_t>(clearance_every) == 0) {
      world.set_prefilter(false);
      const StateCheck reference = world.Check(q, true);
      world.set_prefilter(true);
      ExpectSame(reference, world.Check(q, true), true, where + ", with clearance");
      seen.clearances += std::isfinite(reference.clearance) && !reference.in_collision;
    }
  }
  return seen;
}

TEST(CollisionPrefilter, AgreesWithEveryPairThroughFclOnTheShippedIiwa) {
  SourceManager sources;
  DiagnosticSink sink;
  UrdfOptions options;
  options.tip_link = "iiwa_link_ee";
  auto robot = LoadUrdf(LR_SOURCE_DIR "/models/robots/iiwa14.urdf", options, sources, sink, Span{});
  UrdfOptions tool_options;
  tool_options.chain = false;
  auto tool = LoadUrdf(LR_SOURCE_DIR "/models/robots/parallel_gripper.urdf", tool_options, sources,
                       sink, Span{});
  ASSERT_TRUE(robot && tool);
  // Boxes, cylinders and spheres around the arm at every height, a table under it, an object.
  std::vector<WorldBody> bodies;
  std::mt19937_64 place(5);
  std::uniform_real_distribution<double> unit(0, 1);
  const CollisionShape::Kind kinds[] = {CollisionShape::Kind::kBox,
                                        CollisionShape::Kind::kCylinder,
                                        CollisionShape::Kind::kSphere};
  for (int i = 0; i < 24; ++i) {
    const double angle = 2 * M_PI * i / 24;
    const double radius = 0.4 + 0.6 * unit(place);
    bodies.push_back(Body("obstacle" + std::to_string(i), kinds[i % 3],
                          {radius * std::cos(angle), radius * std::sin(angle), 1.2 * unit(place)},
                          0.05 + 0.15 * unit(place)));
  }
  WorldBody table = Body("table", CollisionShape::Kind::kBox, {0, 0, -0.06}, 1);
  table.shape.size = Eigen::Vector3d(1.6, 1.6, 0.04);
  table.shape.X_LG.linear().setIdentity();
  bodies.push_back(table);
  bodies.push_back(Body("part", CollisionShape::Kind::kBox, {0.5, 0.1, 0.3}, 0.06, true));
  CollisionWorld world(*robot, Eigen::Isometry3d::Identity(), &*tool, robot->tip_link, bodies);
  world.SetAllowedContacts({{"gripper_finger_left", "part"}, {"iiwa_link_7", "obstacle3"}});
  const std::vector<Eigen::VectorXd> states = RandomStates(*robot, 3000, 21);

  const Seen lying = Compare(world, states, 3);
  EXPECT_GT(lying.colliding, 300);
  EXPECT_GT(lying.free, 300);
  EXPECT_GT(lying.self, 10);
  EXPECT_GT(lying.clearances, 200);

  // Held between the fingers, moving with the tool; a pair ignored as the simulation does after
  // a grasp; then set down elsewhere.
  Eigen::Isometry3d X_MO = Eigen::Isometry3d::Identity();
  X_MO.translation() = Eigen::Vector3d(0, 0, 0.15);
  world.Attach("part", X_MO);
  world.SetIgnoredContacts({{"part", "table"}});
  const Seen held = Compare(world, std::vector(states.begin(), states.begin() + 1500), 3);
  EXPECT_GT(held.colliding, 150);
  EXPECT_GT(held.free, 150);
  // The held object is where the last Check put it, whichever path placed it.
  const Eigen::Isometry3d at_last = world.BodyPose("part");
  world.set_prefilter(false);
  world.Check(states[1499], false);
  EXPECT_TRUE(world.BodyPose("part").isApprox(at_last, 0)) << "held object placed differently";
  world.set_prefilter(true);
  world.Attach("", Eigen::Isometry3d::Identity());
  world.SetIgnoredContacts({});
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(-0.3, 0.4, 0.5);
  world.SetObjectPose("part", X_WO);
  const Seen moved = Compare(world, std::vector(states.begin(), states.begin() + 600), 3);
  EXPECT_GT(moved.colliding + moved.free, 0);
}

// A published robot in a cell with a table, built as `verify` builds it.
struct SharedCell {
  std::unique_ptr<CheckRun> run;
  DiagnosticSink sink;
  std::unique_ptr<KinematicCell> cell;
};

std::unique_ptr<SharedCell> BuildShared(const std::string& name, const std::string& devices,
                                        const std::string& allow, const std::string& robot) {
  const fs::path dir = fs::temp_directory_path() / ("lr-prefilter-" + name) / "cells";
  fs::create_directories(dir);
  const fs::path path = dir / "Prefilter.workcell";
  std::ofstream(path) << "package cells;\n\nimport demo.Robot;\n\nworkcell Prefilter {\n" + devices +
                             "  box table size (1.6 m, 1.6 m, 0.04 m) at (0 m, 0 m, -0.07 m);\n" +
                             allow + "  bind Arm -> " + robot + ";\n}\n";
  auto built = std::make_unique<SharedCell>();
  built->run = RunCheck(CheckOptionsFor({path.string(), kFixtures + "/demo"}, {kFixtures},
                                        path.string()));
  const ModelSymbol* workcell = nullptr;
  for (std::size_t i = 0; i < built->run->models.files.size(); ++i) {
    const ModelSymbol* model = built->run->symbols->ModelOfFile(i);
    if (model != nullptr && model->kind == ast::ModelKind::kWorkcell) workcell = model;
  }
  if (workcell == nullptr) return built;
  VerifyOptions options;
  options.packages = {{"drake", kRobots + "/drake"},
                      {"wsg_50_description", kRobots + "/wsg_50_description"},
                      {"example-robot-data", kRobots + "/example-robot-data"}};
  built->cell = lr::BuildKinematicCell(*built->run->program, *workcell, built->run->models.sources,
                                   built->sink, options);
  return built;
}

void CompareShared(const SharedCell& shared, int states, int clearance_every) {
  ASSERT_TRUE(shared.cell && shared.cell->usable());
  auto& cell = shared.cell->internal();
  // The cell's own world (its filters and the table), and beside it one with obstacles near the
  // arm, so that meshes meet boxes and cylinders too.
  std::vector<WorldBody> bodies;
  WorldBody table = Body("table", CollisionShape::Kind::kBox, {0, 0, -0.07}, 1);
  table.shape.size = Eigen::Vector3d(1.6, 1.6, 0.04);
  table.shape.X_LG.linear().setIdentity();
  bodies.push_back(table);
  bodies.push_back(Body("post", CollisionShape::Kind::kCylinder, {0.45, 0.2, 0.4}, 0.1));
  // No sphere: FCL 0.7's mesh-sphere distance returns values near 1e-320 for pairs far apart
  // (its sphere-triangle leaf test), so there is no reference to agree with.
  bodies.push_back(Body("block", CollisionShape::Kind::kBox, {-0.3, 0.4, 0.6}, 0.2));
  bodies.push_back(Body("crate", CollisionShape::Kind::kBox, {0.1, -0.5, 0.3}, 0.25));
  CollisionWorld crowded(*cell.robot, Eigen::Isometry3d::Identity(),
                         cell.tool ? &*cell.tool : nullptr, cell.mount_link, bodies, cell.X_MTool,
                         cell.world->filters());
  const std::vector<Eigen::VectorXd> random = RandomStates(*cell.robot, states, 77);
  const Seen own = Compare(*cell.world, random, clearance_every);
  EXPECT_GT(own.colliding, 0);
  EXPECT_GT(own.free, 0);
  EXPECT_GT(own.clearances, 0);
  const Seen near = Compare(crowded, random, clearance_every);
  EXPECT_GT(near.colliding, own.colliding);
  EXPECT_GT(near.clearances, 0);
}

#define REQUIRE_ROBOTS()                                                                        \
  if (!fs::is_directory(kRobots))                                                               \
  LR_MISSING_TOOL() << "the published robot descriptions are not at " << kRobots                \
                    << " (../shared/robots next to the checkout)"

TEST(CollisionPrefilter, AgreesOnTheSharedIiwaWithWsg50Meshes) {
  REQUIRE_ROBOTS();
  const auto shared = BuildShared(
      "iiwa",
      "  robot iiwa urdf \"" + kRobots +
          "/drake/manipulation/models/iiwa_description/urdf/iiwa14_primitive_collision.urdf\" "
          "base (0 m, 0 m, 0 m);\n  tool wsg urdf \"" + kRobots +
          "/wsg_50_description/urdf/wsg_50_mesh_collision.urdf\" mount iiwa_link_7 at (0 m, 0 m, "
          "0.114 m) rpy (90 deg, 0 deg, 90 deg) tcp (0 m, 0 m, 0.25 m);\n",
      "  allow iiwa_link_5 with iiwa_link_7;\n", "iiwa");
  // The reference clearance takes about 80 ms a state here (the meshes' distances).
  CompareShared(*shared, 1200, 40);
}

TEST(CollisionPrefilter, AgreesOnTheSharedPandaWithStlMeshes) {
  REQUIRE_ROBOTS();
  const auto shared = BuildShared(
      "panda",
      "  robot panda urdf \"" + kRobots +
          "/example-robot-data/robots/panda_description/urdf/panda.urdf\" srdf \"" + kRobots +
          "/example-robot-data/robots/panda_description/srdf/panda.srdf\" tip panda_link8 base "
          "(0 m, 0 m, 0 m);\n",
      "", "panda");
  CompareShared(*shared, 1200, 10);
}

}  // namespace
}  // namespace lr::verification
