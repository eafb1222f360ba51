// `lightrocks verify` on published robot descriptions (../shared/robots, README.md there): the
// drake iiwa14 in three collision models with the WSG-50, the drake Franka Panda arm with its
// hand as a tool, and the example-robot-data Panda with its MoveIt SRDF. Each set-up is verified
// in a cell with a table and a post: taught poses made by forward kinematics must be clear of
// self-collision and solved back within 0.1 mm, a pose too far away and a joint pose over a
// limit are LR601 (with the reach checked against our own sampling), and a PTP through the post
// is LR603 with a detour.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <sstream>


#include "pipeline/check.h"
#include "pipeline/kinematic.h"
#include "reports/kinematic_tables.h"
#include "reports/text_report.h"
#include "verification/internal/kinematics.h"
#include "verification/internal/workcell_world.h"
#include "verification/kinematic_cell.h"
#include "verification/verify.h"
#include "tests/missing_tool.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

const std::string kRobots = LR_SOURCE_DIR "/../shared/robots";
const std::string kFixtures = LR_SOURCE_DIR "/tests/verification/real_robots";

using Deg = std::array<double, 7>;

struct RealSetup {
  std::string name;
  std::string devices;  // the `robot` and `tool` items, `%R` for kRobots
  std::string allow;    // `allow` items
  std::string robot;    // the robot's name
  double shoulder_z;    // the shoulder (second joint) above the base, read off the URDF
  Deg home, p1, p2, p3;
  Deg cross;  // `left` is this turned to +45° about joint 1, `right` to -45°
  Deg over;   // over a joint limit
  bool lr617 = false;
};

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    text.replace(at, from.size(), to);
    at += to.size();
  }
  return text;
}

std::string Number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.9f", v);
  return buffer;
}

std::string JointsItem(const std::string& name, const Deg& q) {
  std::string s = "  pose " + name + " joints (";
  for (std::size_t j = 0; j < q.size(); ++j) s += (j ? ", " : "") + Number(q[j]) + " deg";
  return s + ");\n";
}

// Extrinsic XYZ roll, pitch, yaw (deg) of a unit quaternion (w, x, y, z).
std::array<double, 3> Rpy(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double r00 = 1 - 2 * (y * y + z * z), r10 = 2 * (x * y + w * z);
  const double r20 = 2 * (x * z - w * y), r21 = 2 * (y * z + w * x), r22 = 1 - 2 * (x * x + y * y);
  const double d = 180 / M_PI;
  return {std::atan2(r21, r22) * d, std::asin(std::clamp(-r20, -1.0, 1.0)) * d,
          std::atan2(r10, r00) * d};
}

std::string CartesianItem(const std::string& name, const Placement& X) {
  const auto rpy = Rpy(X.rotation);
  return "  pose " + name + " at (" + Number(X.position[0]) + " m, " + Number(X.position[1]) +
         " m, " + Number(X.position[2]) + " m) rpy (" + Number(rpy[0]) + " deg, " +
         Number(rpy[1]) + " deg, " + Number(rpy[2]) + " deg);\n";
}

Deg Turned(Deg q, double j1) {
  q[0] = j1;
  return q;
}

std::string Workcell(const RealSetup& s, const std::string& poses, const std::string& obstacles) {
  return "package cells;\n\nimport demo.Robot;\n\nworkcell Real {\n" +
         Replace(s.devices, "%R", kRobots) +
         "  box table size (1.6 m, 1.6 m, 0.04 m) at (0 m, 0 m, -0.07 m);\n" + obstacles +
         poses + s.allow + "  bind Arm -> " + s.robot + ";\n}\n";
}

fs::path WriteCell(const std::string& setup, const std::string& stage, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("lr-real-robots-" + setup + "-" + stage);
  fs::create_directories(dir / "cells");
  const fs::path path = dir / "cells" / "Real.workcell";
  std::ofstream(path) << text;
  return path;
}

std::vector<std::pair<std::string, std::string>> Packages() {
  return {{"drake", kRobots + "/drake"},
          {"wsg_50_description", kRobots + "/wsg_50_description"},
          {"example-robot-data", kRobots + "/example-robot-data"}};
}

// A workcell built as `lightrocks verify` builds it.
struct BuiltCell {
  std::unique_ptr<CheckRun> run;
  DiagnosticSink sink;
  std::unique_ptr<KinematicCell> cell;
  std::string findings;  // the LR610 messages, for failures
};

std::unique_ptr<BuiltCell> Build(const fs::path& path) {
  auto built = std::make_unique<BuiltCell>();
  built->run = RunCheck(CheckOptionsFor({path.string(), kFixtures + "/demo"}, {kFixtures},
                                        path.string()));
  const ModelSymbol* workcell = nullptr;
  for (std::size_t i = 0; i < built->run->models.files.size(); ++i) {
    const ModelSymbol* model = built->run->symbols->ModelOfFile(i);
    if (model != nullptr && model->kind == ast::ModelKind::kWorkcell) workcell = model;
  }
  if (workcell == nullptr) return built;
  VerifyOptions options;
  options.packages = Packages();
  built->cell =
      BuildKinematicCell(*built->run->program, *workcell, built->run->models.sources, built->sink,
                         options);
  for (const Diagnostic& d : built->sink.diagnostics()) built->findings += d.message + "\n";
  return built;
}

// `verify` of the demo models in the workcell at `path` (the pipeline's, pipeline/kinematic.h).
KinematicResult VerifyCell(const fs::path& path, double* seconds) {
  KinematicOptions options = KinematicOptionsFor({kFixtures + "/demo"}, {kFixtures}, path.string());
  options.verify.packages = Packages();
  const auto start = std::chrono::steady_clock::now();
  KinematicResult k = RunVerification(options);
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return k;
}

// The findings and tables as `verify` prints them, for failure messages.
std::string Dump(const KinematicResult& k) {
  return RenderText(k.run->diagnostics, k.run->models.sources) + RenderVerifyTables(k.report);
}

std::string CodeOf(const Diagnostic& d) { return std::string(Info(d.code).name); }

double Distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

Joints Radians(const Deg& q) {
  Joints out;
  for (double v : q) out.push_back(v * M_PI / 180);
  return out;
}

void CheckSetup(const RealSetup& s) {
  SCOPED_TRACE(s.name);
  // 1. The cell with every pose as joints, for the forward kinematics.
  const Deg left = Turned(s.cross, 45), right = Turned(s.cross, -45), mid = Turned(s.cross, 0);
  const std::string joint_poses = JointsItem("home", s.home) + JointsItem("p1", s.p1) +
                                  JointsItem("p2", s.p2) + JointsItem("p3", s.p3) +
                                  JointsItem("left", left) + JointsItem("right", right) +
                                  JointsItem("over", s.over) +
                                  "  pose far at (2.5 m, 0 m, 0.5 m) rpy (180 deg, 0 deg, 0 deg);\n";
  auto fk = Build(WriteCell(s.name, "fk", Workcell(s, joint_poses, "")));
  ASSERT_TRUE(fk->cell && fk->cell->usable()) << fk->findings;
  ASSERT_EQ(fk->cell->dof(), 7u) << fk->findings;
  KinematicCell& cell = *fk->cell;

  // The reach by our own sampling: the farthest TCP from the shoulder over random configurations.
  const auto& kin = *cell.internal().kinematics;
  const std::array<double, 3> shoulder{0, 0, s.shoulder_z};
  std::mt19937_64 rng(7);
  double sampled_reach = 0;
  for (int k = 0; k < 20000; ++k) {
    Joints q(7);
    for (std::size_t j = 0; j < 7; ++j) {
      q[j] = std::uniform_real_distribution<double>(kin.lower()[j], kin.upper()[j])(rng);
    }
    sampled_reach = std::max(sampled_reach, Distance(cell.Tcp(q).position, shoulder));
  }

  // 2. The cell itself: the taught poses as the TCP placements, and a post where the TCP is
  // halfway between `left` and `right`.
  std::map<std::string, Placement> taught;
  for (const auto& [name, q] : {std::pair{"p1", s.p1}, {"p2", s.p2}, {"p3", s.p3}}) {
    taught[name] = cell.Tcp(Radians(q));
  }
  const Placement at_post = cell.Tcp(Radians(mid));
  const double post_length = at_post.position[2] + 0.15;
  const std::string post = "  cylinder post radius 40 mm length " + Number(post_length) +
                           " m at (" + Number(at_post.position[0]) + " m, " +
                           Number(at_post.position[1]) + " m, " + Number(post_length / 2) +
                           " m);\n";
  std::string poses = JointsItem("home", s.home) + JointsItem("left", left) +
                      JointsItem("right", right) + JointsItem("over", s.over) +
                      "  pose far at (2.5 m, 0 m, 0.5 m) rpy (180 deg, 0 deg, 0 deg);\n";
  for (const auto& [name, X] : taught) poses += CartesianItem(name, X);
  const fs::path path = WriteCell(s.name, "cell", Workcell(s, poses, post));
  double seconds = 0;
  const KinematicResult report = VerifyCell(path, &seconds);
  ASSERT_TRUE(report.ok()) << path << ": " << report.problem_message;
  const std::string dump = Dump(report);
  // About 0.3-2.5 s on the 2-core build machine; the bound leaves room for a loaded machine.
  EXPECT_LT(seconds, 10.0) << "verify took " << seconds << " s";

  // No self-collision anywhere: no LR602 or LR603 between two links of the robot and tool.
  std::set<std::string> links;
  const auto& internal = cell.internal();
  for (const auto& link : internal.robot->links) links.insert(link.name);
  if (internal.tool) {
    for (const auto& link : internal.tool->links) links.insert(link.name);
  }
  const std::regex pair_re("`([^`]+)` (?:collides )?with `([^`]+)`");
  bool far = false, over = false, cross = false, lr617 = false;
  for (const Diagnostic& finding : report.run->diagnostics) {
    const std::string code = CodeOf(finding), message = finding.message;
    if (code == "LR602" || code == "LR603") {
      std::smatch m;
      for (auto it = std::sregex_iterator(message.begin(), message.end(), pair_re);
           it != std::sregex_iterator(); ++it) {
        EXPECT_FALSE(links.count((*it)[1]) && links.count((*it)[2]))
            << "self-collision: " << message;
      }
    }
    if (code == "LR601" && message.find("`far`") != std::string::npos) {
      far = true;
      std::smatch m;
      ASSERT_TRUE(std::regex_search(message, m, std::regex("reaches ([0-9.]+) m"))) << message;
      const double reach = std::stod(m[1]);
      EXPECT_NEAR(reach, sampled_reach, 0.01 * sampled_reach) << message;
      std::printf("[   info   ] %s: verify %.2f s, reach %.3f m, sampled %.3f m\n", s.name.c_str(),
                  seconds, reach, sampled_reach);
    }
    if (code == "LR601" && message.find("`over`") != std::string::npos) over = true;
    if (code == "LR603" && message.find("from `left` to `right`") != std::string::npos) {
      cross = true;
      EXPECT_NE(finding.help.value_or("").find("via joints"), std::string::npos) << message;
    }
    if (code == "LR617") lr617 = true;
    if (code == "LR610") ADD_FAILURE() << message;
  }
  EXPECT_TRUE(far) << dump;
  EXPECT_TRUE(over) << dump;
  EXPECT_TRUE(cross) << dump;
  EXPECT_EQ(lr617, s.lr617) << dump;

  // The IK answers, re-checked by our forward kinematics.
  std::set<std::string> solved;
  for (const PoseRow& row : report.report.poses) {
    const std::string& name = row.pose;
    if (!taught.count(name)) continue;
    EXPECT_EQ(row.verdict, PoseVerdict::kOk) << name << ": " << PoseVerdictText(row.verdict);
    const Joints& q = row.q;
    ASSERT_EQ(q.size(), 7u) << name;
    EXPECT_LE(Distance(cell.Tcp(q).position, taught[name].position), 1e-4) << name;
    solved.insert(name);
  }
  EXPECT_EQ(solved.size(), 3u) << dump;
}

bool HaveRobots() { return fs::is_directory(kRobots); }

#define REQUIRE_ROBOTS()                                                                   \
  if (!HaveRobots()) LR_MISSING_TOOL() << "the published robot descriptions are not at " << kRobots \
                                       << " (../shared/robots next to the checkout)"

const char* kWsg =
    "  tool wsg urdf \"%R/wsg_50_description/urdf/wsg_50_mesh_collision.urdf\" mount iiwa_link_7 "
    "at (0 m, 0 m, 0.114 m) rpy (90 deg, 0 deg, 90 deg) tcp (0 m, 0 m, 0.25 m);\n";

RealSetup Iiwa(const std::string& name, const std::string& urdf, const std::string& allow) {
  RealSetup s;
  s.name = name;
  s.devices = "  robot iiwa urdf \"%R/drake/manipulation/models/iiwa_description/urdf/" + urdf +
              "\" base (0 m, 0 m, 0 m);\n" + kWsg;
  s.allow = allow;
  s.robot = "iiwa";
  s.shoulder_z = 0.36;
  s.home = {90, 20, 0, -70, 0, 90, 0};
  s.p1 = {120, 40, 0, -70, 0, 60, 0};
  s.p2 = {150, 50, 10, -60, 0, 60, 0};
  s.p3 = {90, 45, -10, -80, 20, 50, 30};
  s.cross = {0, 40, 0, -70, 0, 60, 0};
  s.over = {0, 130, 0, -60, 0, 60, 0};
  return s;
}

RealSetup Panda(const std::string& name, const std::string& devices) {
  RealSetup s;
  s.name = name;
  s.devices = devices;
  s.robot = "panda";
  s.shoulder_z = 0.333;
  s.home = {90, -20, 0, -120, 0, 100, 45};
  s.p1 = {120, 10, 0, -130, 0, 140, 45};
  s.p2 = {150, 20, 0, -120, 10, 140, 0};
  s.p3 = {100, 0, 20, -140, 0, 140, 60};
  s.cross = {0, 10, 0, -130, 0, 140, 45};
  s.over = {0, 110, 0, -120, 0, 100, 45};
  return s;
}

TEST(RealRobots, IiwaPrimitiveWithWsg50) {
  REQUIRE_ROBOTS();
  CheckSetup(Iiwa("iiwa-primitive", "iiwa14_primitive_collision.urdf",
                  "  allow iiwa_link_5 with iiwa_link_7;\n"));
}

TEST(RealRobots, IiwaSpheresNeedNoAllow) {
  REQUIRE_ROBOTS();
  CheckSetup(Iiwa("iiwa-spheres", "iiwa14_spheres_collision.urdf", ""));
}

TEST(RealRobots, IiwaPolytopeHasGeometryOnLink7Only) {
  REQUIRE_ROBOTS();
  RealSetup s = Iiwa("iiwa-polytope", "iiwa14_polytope_collision.urdf", "");
  s.lr617 = true;
  CheckSetup(s);
}

TEST(RealRobots, DrakePandaWithHand) {
  REQUIRE_ROBOTS();
  CheckSetup(Panda(
      "drake-panda",
      "  robot panda urdf \"%R/drake/manipulation/models/franka_description/urdf/panda_arm.urdf\" "
      "base (0 m, 0 m, 0 m);\n"
      "  tool hand urdf \"%R/drake/manipulation/models/franka_description/urdf/hand.urdf\" mount "
      "panda_link8 rpy (0 deg, 0 deg, -45 deg) tcp (0 m, 0 m, 0.1034 m);\n"));
}

const char* kErdPanda =
    "  robot panda urdf \"%R/example-robot-data/robots/panda_description/urdf/panda.urdf\" srdf "
    "\"%R/example-robot-data/robots/panda_description/srdf/panda.srdf\"";

TEST(RealRobots, ExampleRobotDataPandaWithSrdf) {
  REQUIRE_ROBOTS();
  CheckSetup(Panda("erd-panda", std::string(kErdPanda) + " tip panda_link8 base (0 m, 0 m, 0 m);\n"));
}

TEST(RealRobots, ExampleRobotDataPandaWithoutTipIsLR610) {
  REQUIRE_ROBOTS();
  const RealSetup s = Panda("erd-panda-notip", std::string(kErdPanda) + " base (0 m, 0 m, 0 m);\n");
  auto built = Build(WriteCell(s.name, "fk", Workcell(s, JointsItem("home", s.home), "")));
  std::string lr610;
  for (const Diagnostic& d : built->sink.diagnostics()) {
    if (d.code != Code::LR610) continue;
    lr610 += d.message + "\n" + d.help.value_or("") + "\n";
    for (const DiagnosticNote& note : d.notes) lr610 += note.message + "\n";
  }
  EXPECT_FALSE(built->cell && built->cell->usable()) << built->findings;
  EXPECT_NE(lr610.find("panda_leftfinger"), std::string::npos) << lr610;
  EXPECT_NE(lr610.find("panda_rightfinger"), std::string::npos) << lr610;
}

}  // namespace
}  // namespace lr

namespace lr {
namespace {

// The primitive iiwa's link 5 cylinder and link 7 mesh overlap by about 1 mm: without `allow`
// the finding says how often the pair collides and which `allow` to add; a misspelt `allow`
// is LR105 with a suggestion.
TEST(RealRobots, OverlappingPairSaysHowOftenItCollides) {
  REQUIRE_ROBOTS();
  const RealSetup s = Iiwa("iiwa-overlap", "iiwa14_primitive_collision.urdf",
                           "  allow iiwa_link_5 with iiwa_lnk_7;\n");
  const std::string poses = JointsItem("home", s.home) + JointsItem("p1", s.p1) +
                            JointsItem("p2", s.p2) + JointsItem("p3", s.p3);
  double seconds = 0;
  const KinematicResult out = VerifyCell(WriteCell(s.name, "cell", Workcell(s, poses, "")), &seconds);
  ASSERT_TRUE(out.ok()) << out.problem_message;
  bool rate_note = false, typo = false;
  for (const Diagnostic& finding : out.run->diagnostics) {
    const std::string code = CodeOf(finding);
    if (code == "LR105") {
      typo = finding.message.find("`iiwa_lnk_7`") != std::string::npos &&
             finding.help == "did you mean `iiwa_link_7`?";
    }
    if (code != "LR602") continue;
    EXPECT_NE(finding.message.find("mm deep"), std::string::npos);
    EXPECT_EQ(finding.joints.size(), 7u);  // the configuration, in rad
    for (const DiagnosticNote& note : finding.notes) {
      const std::string& text = note.message;
      if (text.find("`iiwa_link_5` and `iiwa_link_7` collide in") != std::string::npos &&
          text.find("% of random configurations") != std::string::npos) {
        rate_note = true;
      }
    }
    EXPECT_NE(finding.help.value_or("").find("allow iiwa_link_5 with iiwa_link_7;"),
              std::string::npos);
  }
  EXPECT_TRUE(rate_note) << Dump(out);
  EXPECT_TRUE(typo) << Dump(out);
  // The pose table shows the depth of the colliding pair, never a clearance.
  for (const PoseRow& row : out.report.poses) {
    if (row.verdict != PoseVerdict::kCollides) continue;
    EXPECT_FALSE(std::isfinite(row.clearance));
    EXPECT_GT(row.penetration, 0.0);
  }
}

}  // namespace
}  // namespace lr

namespace lr {
namespace {

// The SRDF's `<group_state name="default">` is a taught joint pose: its seven arm joints, in rad.
TEST(RealRobots, SrdfGroupStateIsATaughtPose) {
  REQUIRE_ROBOTS();
  const RealSetup s = Panda("erd-panda-states", std::string(kErdPanda) + " tip panda_link8 base (0 m, 0 m, 0 m);\n");
  auto built = Build(WriteCell(s.name, "states", Workcell(s, JointsItem("home", s.home), "")));
  ASSERT_TRUE(built->cell && built->cell->usable()) << built->findings;
  KinematicCell& cell = *built->cell;
  ASSERT_TRUE(cell.HasPose("default"));
  const KinematicCell::PoseSolution state =
      cell.Solve("default", *cell.home(), cell.InitialLayout());
  ASSERT_TRUE(state.reachable);
  const Joints expected = {0, -0.785398, 0, -2.35619, 0, 1.5707, 0.785398};
  ASSERT_EQ(state.q.size(), expected.size());
  for (std::size_t j = 0; j < expected.size(); ++j) EXPECT_NEAR(state.q[j], expected[j], 1e-12);
}

}  // namespace
}  // namespace lr
