// `lightrocks verify` on the published robot descriptions in ../shared/robots (drake iiwa14 with
// primitive collision geometry and the WSG-50; drake Franka Panda arm with its hand; the
// example-robot-data Panda with its MoveIt SRDF), each in a cell with a table, 10 taught
// Cartesian poses (made by forward kinematics of seeded random collision-free configurations)
// and one skill of 20 PTP motions through them, and `lightrocks report` of the same (its ratio to
// verify is issue 16's measure). Then full-state collision checks per second on seeded random
// configurations, with the robot's collision filters (SRDF `disable_collisions`, drake filter
// groups, the workcell's `allow`) and without them, and clearance queries; the checks and the
// clearances each also every pair through FCL (`set_prefilter(false)`, the baseline in the same
// run). Numbers only, no assertions.
//
//   build/bench/lr_bench_real_robots [CHECKOUT]      (bench/run_real_robots_bench.sh)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "pipeline/check.h"
#include "sim/program_cell.h"
#include "verification/internal/collision_world.h"
#include "verification/internal/kinematics.h"
#include "verification/internal/workcell_world.h"
#include "verification/kinematic_cell.h"
#include "verification/verify.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace lr;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string Number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.9f", v);
  return buffer;
}

std::array<double, 3> Rpy(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double r00 = 1 - 2 * (y * y + z * z), r10 = 2 * (x * y + w * z);
  const double r20 = 2 * (x * z - w * y), r21 = 2 * (y * z + w * x), r22 = 1 - 2 * (x * x + y * y);
  const double d = 180 / M_PI;
  return {std::atan2(r21, r22) * d, std::asin(std::clamp(-r20, -1.0, 1.0)) * d,
          std::atan2(r10, r00) * d};
}

struct Setup {
  const char* name;
  std::string devices;  // robot and tool items
  std::string allow;
  std::string robot;
  std::vector<double> home_deg;
};

const char* kRobotCd =
    "package demo;\n\n<<robot>> classdiagram Robot {\n  interface Arm {\n"
    "    <<ptp>> void moveTo(Pose target, Velocity speed);\n  }\n}\n";
const char* kPtp =
    "package demo;\n\naction Ptp {\n  parameters {\n    Arm arm;\n    Pose target;\n"
    "    Velocity speed = 250 mm/s;\n  }\n  execution {\n    arm.moveTo(target, speed);\n  }\n"
    "  exit reached: true;\n}\n";

// 20 PTP motions: from `home` to p0, then through p1..p9 and back by every other pose.
std::string BenchSkill() {
  const int order[20] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 7, 5, 3, 1, 0, 2, 4, 6, 8, 9};
  std::string s = "package demo;\n\nskill Bench {\n  outcomes done;\n\n";
  for (int i = 0; i < 20; ++i) s += "  Ptp n" + std::to_string(i) + ";\n";
  s += "\n  start -> n0 (target = @p" + std::to_string(order[0]) + ");\n";
  for (int i = 1; i < 20; ++i) {
    s += "  n" + std::to_string(i - 1) + " -> n" + std::to_string(i) + " (target = @p" +
         std::to_string(order[i]) + ");\n";
  }
  return s + "  n19 -> done;\n}\n";
}

std::string Cell(const Setup& s, const std::string& robots, const std::string& poses) {
  std::string devices = s.devices;
  for (std::size_t at = devices.find("%R"); at != std::string::npos; at = devices.find("%R")) {
    devices.replace(at, 2, robots);
  }
  std::string home = "  pose home joints (";
  for (std::size_t j = 0; j < s.home_deg.size(); ++j) {
    home += (j ? ", " : "") + Number(s.home_deg[j]) + " deg";
  }
  home += ");\n";
  return "package cells;\n\nimport demo.Robot;\n\nworkcell Bench {\n" + devices +
         "  box table size (1.6 m, 1.6 m, 0.04 m) at (0 m, 0 m, -0.07 m);\n" + home + poses +
         s.allow + "  bind Arm -> " + s.robot + ";\n}\n";
}

std::vector<std::pair<std::string, std::string>> Packages(const std::string& robots) {
  return {{"drake", robots + "/drake"},
          {"wsg_50_description", robots + "/wsg_50_description"},
          {"example-robot-data", robots + "/example-robot-data"}};
}

struct Built {
  std::unique_ptr<CheckRun> run;
  DiagnosticSink sink;
  std::unique_ptr<KinematicCell> cell;
};

std::unique_ptr<Built> Build(const fs::path& cell, const fs::path& models,
                             const std::string& robots) {
  auto built = std::make_unique<Built>();
  built->run = RunCheck(CheckOptionsFor({cell.string(), (models / "demo").string()},
                                        {models.string()}, cell.string()));
  const ModelSymbol* workcell = nullptr;
  for (std::size_t i = 0; i < built->run->models.files.size(); ++i) {
    const ModelSymbol* model = built->run->symbols->ModelOfFile(i);
    if (model != nullptr && model->kind == ast::ModelKind::kWorkcell) workcell = model;
  }
  if (workcell == nullptr) return built;
  VerifyOptions options;
  options.packages = Packages(robots);
  built->cell = BuildKinematicCell(*built->run->program, *workcell, built->run->models.sources,
                                   built->sink, options);
  return built;
}

std::vector<Eigen::VectorXd> RandomStates(const verification::Kinematics& kin, int count,
                                          std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Eigen::VectorXd> states;
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd q(kin.dof());
    for (std::size_t j = 0; j < kin.dof(); ++j) {
      q[j] = kin.lower()[j] + unit(rng) * (kin.upper()[j] - kin.lower()[j]);
    }
    states.push_back(q);
  }
  return states;
}

// Free() on every state, `rounds` times: checks per second and how many collide.
std::pair<double, int> ChecksPerSecond(const verification::CollisionWorld& world,
                                       const std::vector<Eigen::VectorXd>& states, int rounds) {
  int colliding = 0;
  const auto start = Clock::now();
  for (int r = 0; r < rounds; ++r) {
    for (const Eigen::VectorXd& q : states) colliding += world.Free(q) ? 0 : 1;
  }
  return {static_cast<double>(rounds) * static_cast<double>(states.size()) / Seconds(start),
          colliding / rounds};
}

}  // namespace

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : ".";
  const std::string robots = fs::weakly_canonical(root + "/../shared/robots").string();
  if (!fs::is_directory(robots)) {
    std::fprintf(stderr, "no published robot descriptions at %s\n", robots.c_str());
    return 2;
  }
  const std::string erd =
      "  robot panda urdf \"%R/example-robot-data/robots/panda_description/urdf/panda.urdf\"";
  const std::string srdf =
      " srdf \"%R/example-robot-data/robots/panda_description/srdf/panda.srdf\"";
  const std::vector<Setup> setups = {
      {"drake iiwa14 primitive + WSG-50",
       "  robot iiwa urdf \"%R/drake/manipulation/models/iiwa_description/urdf/"
       "iiwa14_primitive_collision.urdf\" base (0 m, 0 m, 0 m);\n"
       "  tool wsg urdf \"%R/wsg_50_description/urdf/wsg_50_mesh_collision.urdf\" mount "
       "iiwa_link_7 at (0 m, 0 m, 0.114 m) rpy (90 deg, 0 deg, 90 deg) tcp (0 m, 0 m, 0.25 m);\n",
       "  allow iiwa_link_5 with iiwa_link_7;\n", "iiwa", {90, 20, 0, -70, 0, 90, 0}},
      {"drake Panda arm + hand",
       "  robot panda urdf \"%R/drake/manipulation/models/franka_description/urdf/panda_arm.urdf\" "
       "base (0 m, 0 m, 0 m);\n"
       "  tool hand urdf \"%R/drake/manipulation/models/franka_description/urdf/hand.urdf\" mount "
       "panda_link8 rpy (0 deg, 0 deg, -45 deg) tcp (0 m, 0 m, 0.1034 m);\n",
       "", "panda", {90, -20, 0, -120, 0, 100, 45}},
      {"example-robot-data Panda + SRDF", erd + srdf + " tip panda_link8 base (0 m, 0 m, 0 m);\n",
       "", "panda", {90, -20, 0, -120, 0, 100, 45}},
      {"example-robot-data Panda, no SRDF", erd + " tip panda_link8 base (0 m, 0 m, 0 m);\n", "",
       "panda", {90, -20, 0, -120, 0, 100, 45}},
  };

  const fs::path dir = fs::temp_directory_path() / "lr-bench-real-robots";
  fs::remove_all(dir);
  fs::create_directories(dir / "models" / "demo");
  fs::create_directories(dir / "cells");
  std::ofstream(dir / "models" / "demo" / "Robot.cd") << kRobotCd;
  std::ofstream(dir / "models" / "demo" / "Ptp.action") << kPtp;
  std::ofstream(dir / "models" / "demo" / "Bench.skill") << BenchSkill();

  std::string verify_table =
      "| set-up | poses | motions | errors | warnings | verify s | report s | report / verify |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  std::string check_table =
      "| set-up | checked pairs | colliding (of 20,000) | checks/s, every pair through FCL | "
      "checks/s | ratio | no filters: checked pairs | colliding | checks/s |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::string clearance_table =
      "| set-up | `Clearance` calls/s, every pair through FCL | calls/s | ratio | largest "
      "difference m |\n|---|---:|---:|---:|---:|\n";
  int status = 0;
  for (std::size_t k = 0; k < setups.size(); ++k) {
    const Setup& s = setups[k];
    const fs::path fk_path = dir / "cells" / "Bench.workcell";
    std::ofstream(fk_path) << Cell(s, robots, "");
    auto fk = Build(fk_path, dir / "models", robots);
    if (!fk->cell || !fk->cell->usable()) {
      std::fprintf(stderr, "%s: the cell cannot be built\n", s.name);
      for (const Diagnostic& d : fk->sink.diagnostics()) std::fprintf(stderr, "  %s\n", d.message.c_str());
      status = 1;
      continue;
    }
    KinematicCell& cell = *fk->cell;
    auto& internal = cell.internal();
    const auto& kin = *internal.kinematics;

    // 10 taught poses: seeded random configurations clear of everything by 2 cm, TCP above 10 cm.
    std::string poses;
    int taught = 0;
    for (const Eigen::VectorXd& q : RandomStates(kin, 100000, 11 + k)) {
      if (taught == 10) break;
      const Joints joints(q.data(), q.data() + q.size());
      const ClearanceResult clearance = cell.Clearance(joints, cell.InitialLayout());
      const Placement X = cell.Tcp(joints);
      if (clearance.in_collision || clearance.distance < 0.02 || X.position[2] < 0.1) continue;
      const auto rpy = Rpy(X.rotation);
      poses += "  pose p" + std::to_string(taught++) + " at (" + Number(X.position[0]) + " m, " +
               Number(X.position[1]) + " m, " + Number(X.position[2]) + " m) rpy (" +
               Number(rpy[0]) + " deg, " + Number(rpy[1]) + " deg, " + Number(rpy[2]) + " deg);\n";
    }
    const fs::path cell_path = dir / "cells" / ("Bench" + std::to_string(k) + ".workcell");
    {
      std::string text = Cell(s, robots, poses);
      text.replace(text.find("workcell Bench"), 14, "workcell Bench" + std::to_string(k));
      std::ofstream(cell_path) << text;
    }

    VerifyCommandOptions options;
    options.check.check.paths = {(dir / "models" / "demo").string()};
    options.check.check.roots = {(dir / "models").string()};
    options.check.check.workcell = cell_path.string();
    options.check.format = OutputFormat::kJson;
    for (const auto& [name, folder] : Packages(robots)) options.packages.push_back(name + "=" + folder);
    std::ostringstream out, err;
    const auto start = Clock::now();
    RunVerifyCommand(options, out, err);
    const double verify_seconds = Seconds(start);
    ReportCommandOptions report_options;
    report_options.verify = options;
    report_options.verify.check.check.paths.push_back(cell_path.string());
    report_options.output = (dir / ("Bench" + std::to_string(k) + ".html")).string();
    std::ostringstream report_out, report_err;
    const auto report_start = Clock::now();
    RunReportCommand(report_options, report_out, report_err);
    const double report_seconds = Seconds(report_start);
    const auto report = nlohmann::json::parse(out.str(), nullptr, false);
    std::size_t pose_rows = 0, motion_rows = 0, errors = 0, warnings = 0;
    if (report.is_object()) {
      pose_rows = report["results"]["poses"].size();
      motion_rows = report["results"]["motions"].size();
      for (const auto& f : report["findings"]) {
        errors += f["severity"] == "error";
        warnings += f["severity"] == "warning";
      }
    } else {
      std::fprintf(stderr, "%s: no JSON report\n%s\n", s.name, err.str().c_str());
    }
    char row[512];
    std::snprintf(row, sizeof row, "| %s | %zu | %zu | %zu | %zu | %.2f | %.2f | %.2f |\n", s.name,
                  pose_rows, motion_rows, errors, warnings, verify_seconds, report_seconds,
                  report_seconds / verify_seconds);
    verify_table += row;

    // Collision checks on 20,000 seeded random configurations: the cell's own world (filters of
    // the robot's package and the workcell's `allow`) and the same robot with no filters.
    const std::vector<Eigen::VectorXd> states = RandomStates(kin, 20000, 1000 + k);
    verification::WorldBody table;
    table.name = "table";
    table.shape.kind = verification::CollisionShape::Kind::kBox;
    table.shape.size = Eigen::Vector3d(1.6, 1.6, 0.04);
    table.shape.X_LG.translation() = Eigen::Vector3d(0, 0, -0.07);
    verification::CollisionFilters with_filters = internal.world->filters();
    verification::CollisionWorld filtered(*internal.robot, Eigen::Isometry3d::Identity(),
                                          internal.tool ? &*internal.tool : nullptr,
                                          internal.mount_link, {table}, internal.X_MTool,
                                          with_filters);
    verification::RobotModel bare = *internal.robot;
    bare.filtered_pairs.clear();
    std::optional<verification::RobotModel> bare_tool = internal.tool;
    if (bare_tool) bare_tool->filtered_pairs.clear();
    verification::CollisionFilters no_filters;
    no_filters.contact_tolerance = with_filters.contact_tolerance;
    verification::CollisionWorld unfiltered(bare, Eigen::Isometry3d::Identity(),
                                            bare_tool ? &*bare_tool : nullptr, internal.mount_link,
                                            {table}, internal.X_MTool, no_filters);
    ChecksPerSecond(filtered, states, 1);  // warm-up
    // Baseline and prefilter alternate, so that both see the same load on a shared machine.
    double rate[2] = {0, 0};
    int with_colliding[2] = {0, 0};
    for (int round = 0; round < 3; ++round) {
      for (int prefilter = 0; prefilter < 2; ++prefilter) {
        filtered.set_prefilter(prefilter == 1);
        const auto [r, colliding] = ChecksPerSecond(filtered, states, 1);
        rate[prefilter] += r / 3;
        with_colliding[prefilter] = colliding;
      }
    }
    if (with_colliding[0] != with_colliding[1]) {
      std::fprintf(stderr, "%s: %d colliding without the prefilter, %d with it\n", s.name,
                   with_colliding[0], with_colliding[1]);
      status = 1;
    }
    const auto [without_rate, without_colliding] = ChecksPerSecond(unfiltered, states, 3);
    // Clearance (distances) on the same 50 states both ways; the baseline is slow with meshes
    // (the iiwa's: about 80 ms a call).
    const ObjectLayout layout = cell.InitialLayout();
    const std::size_t clearance_calls = 50;
    double clearance_seconds[2] = {0, 0};
    double largest_difference = 0;
    for (std::size_t i = 0; i < clearance_calls; ++i) {
      const Eigen::VectorXd& q = states[i];
      const Joints joints(q.data(), q.data() + q.size());
      ClearanceResult result[2];
      for (int prefilter = 0; prefilter < 2; ++prefilter) {
        internal.world->set_prefilter(prefilter == 1);
        const auto clearance_start = Clock::now();
        result[prefilter] = cell.Clearance(joints, layout);
        clearance_seconds[prefilter] += Seconds(clearance_start);
      }
      if (!result[0].in_collision) {
        largest_difference =
            std::max(largest_difference, std::abs(result[0].distance - result[1].distance));
      }
    }
    internal.world->set_prefilter(true);
    std::snprintf(row, sizeof row, "| %s | %zu | %d | %.0f | %.0f | %.2f | %zu | %d | %.0f |\n",
                  s.name, filtered.SelfCollisionPairs().size(), with_colliding[1], rate[0], rate[1],
                  rate[1] / rate[0], unfiltered.SelfCollisionPairs().size(), without_colliding,
                  without_rate);
    check_table += row;
    std::snprintf(row, sizeof row, "| %s | %.0f | %.0f | %.2f | %.1e |\n", s.name,
                  static_cast<double>(clearance_calls) / clearance_seconds[0],
                  static_cast<double>(clearance_calls) / clearance_seconds[1],
                  clearance_seconds[0] / clearance_seconds[1], largest_difference);
    clearance_table += row;
  }
  std::printf("## lightrocks verify, 10 taught Cartesian poses and 20 PTP motions per cell\n\n%s\n",
              verify_table.c_str());
  std::printf("## Full-state collision checks (FK, robot + tool self-collision, table), 20,000 "
              "seeded random configurations, one core\n\n%s\n",
              check_table.c_str());
  std::printf("## KinematicCell::Clearance (every distance the verdict needs), 50 seeded random "
              "configurations\n\n%s",
              clearance_table.c_str());
  return status;
}
