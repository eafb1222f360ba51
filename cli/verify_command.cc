// `lightrocks verify` and `lightrocks simulate`: the flags become the pipeline's options
// (pipeline/kinematic.h), and its result is rendered as text, JSON, SARIF or JUnit.
#include <cmath>
#include <nlohmann/json.hpp>
#include <fstream>
#include <numbers>
#include <ostream>

#include "cli/commands.h"
#include "pipeline/kinematic.h"
#include "reports/kinematic_tables.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "sim/trace.h"
#include "verification/verify.h"

namespace lr {
namespace {

// The tables of `verify` and `simulate` for `--format json` (docs/json-format.md).
std::string ResultsJson(const VerifyReport& verify, const std::vector<SimulationReport>& simulations) {
  using Json = nlohmann::ordered_json;
  Json poses = Json::array();
  for (const PoseRow& row : verify.poses) {
    // Joint values as numbers in rad (m for prismatic joints) at full precision: what a user
    // re-teaches from. The text tables keep 0.1°.
    Json joints = Json::array();
    for (double value : row.q) joints.push_back(value);
    Json pose{{"pose", row.pose},
              {"verdict", PoseVerdictText(row.verdict)},
              {"joints", std::move(joints)},
              {"solved_from", SolvedFromText(row)},
              {"clearance", std::isfinite(row.clearance) ? Json(row.clearance) : Json()},
              {"closest", ClosestText(row)}};
    if (row.verdict == PoseVerdict::kCollides) pose["penetration"] = row.penetration;
    poses.push_back(std::move(pose));
  }
  Json motions = Json::array();
  for (const MotionRow& row : verify.motions) {
    motions.push_back(Json{{"action", row.where}, {"from", row.from}, {"to", row.to},
                           {"kind", MotionKindText(row.kind)},
                           {"held", row.held.empty() ? Json() : Json(row.held)},
                           {"verdict", MotionVerdictText(row)}, {"states_checked", row.samples},
                           {"duration", row.duration}});
  }
  Json sims = Json::array();
  for (const SimulationReport& r : simulations) {
    sims.push_back(Json{{"model", r.root},
                        {"outcomes_reached", r.outcomes},
                        {"paths", r.paths},
                        {"cut_by_cycle_limit", r.cut_paths},
                        {"stopped", r.stopped_paths},
                        {"states", r.states},
                        {"motions_checked", r.motions_checked},
                        {"motions_not_checked", r.motions_unknown},
                        {"complete", r.complete},
                        {"cycle_time", {{"min", r.min_cycle ? Json(*r.min_cycle) : Json()},
                                        {"max", r.max_cycle ? Json(*r.max_cycle) : Json()}}}});
  }
  return Json{{"poses", poses}, {"motions", motions}, {"simulations", sims}}.dump();
}

}  // namespace

std::optional<VerifyOptions> ToVerifyOptions(const VerifyCommandOptions& options,
                                             std::ostream& err) {
  // CLI11's range checks let NaN through (every comparison with it is false).
  for (const auto& [name, value] :
       {std::pair{"--min-clearance-mm", options.min_clearance_mm},
        {"--joint-margin-deg", options.joint_limit_margin_deg},
        {"--resolution-mm", options.resolution_mm}}) {
    if (!std::isfinite(value) || (std::string_view(name) == "--resolution-mm" && value <= 0) ||
        value < 0) {
      err << "lightrocks: error: " << name << ": expected a finite, positive number\n";
      return std::nullopt;
    }
  }
  if (options.plan_iterations < 1) {
    err << "lightrocks: error: --plan-iterations: expected at least 1\n";
    return std::nullopt;
  }
  VerifyOptions verify;
  if (options.motions == "certified") {
    verify.motions = MotionChecking::kCertified;
  } else if (options.motions != "sampled") {
    err << "lightrocks: error: `--motions " << options.motions
        << "`: expected `sampled` or `certified`\n";
    return std::nullopt;
  }
  verify.min_clearance = options.min_clearance_mm / 1000;
  verify.joint_limit_margin = options.joint_limit_margin_deg * std::numbers::pi / 180;
  verify.resolution = options.resolution_mm / 1000;
  verify.plan_iterations = options.plan_iterations;
  verify.jobs = options.jobs;
  for (const std::string& package : options.packages) {
    const auto eq = package.find('=');
    if (eq == std::string::npos || eq == 0) {
      err << "lightrocks: error: `--package " << package << "`: expected NAME=DIR\n";
      return std::nullopt;
    }
    verify.packages.push_back({package.substr(0, eq), package.substr(eq + 1)});
  }
  // Meshes reached by relative paths may lie in the model roots and the checked folders.
  verify.model_roots = MeshFolders(options.check.check);
  return verify;
}

namespace {

// The command line's options as the pipeline's, or the exit code of a usage error.
std::optional<KinematicOptions> ToKinematicOptions(const VerifyCommandOptions& options,
                                                   std::ostream& err) {
  std::optional<VerifyOptions> verify = ToVerifyOptions(options, err);
  if (!verify) return std::nullopt;
  KinematicOptions k;
  k.check = options.check.check;
  k.verify = std::move(*verify);
  if (options.max_cycles < 1) {
    err << "lightrocks: error: `--max-cycles` must be at least 1\n";
    return std::nullopt;
  }
  k.sim.max_cycles = options.max_cycles;
  k.scenario_path = options.scenario;
  if (!options.scenario.empty()) {
    k.sim.mode = SimOptions::Mode::kScenario;
  } else if (options.explore == "first") {
    k.sim.mode = SimOptions::Mode::kFirst;
  } else if (options.explore == "exhaustive") {
    k.sim.mode = SimOptions::Mode::kExhaustive;
  } else {
    err << "lightrocks: error: `--explore " << options.explore
        << "`: expected `exhaustive` or `first` (or give `--scenario FILE`)\n";
    return std::nullopt;
  }
  return k;
}

// The exit code of a run that did not get to the workcell (its problem written to `err`), or
// -1 when it did.
int ProblemExit(KinematicResult& k, const CheckCommandOptions& options, std::ostream& out,
                std::ostream& err) {
  for (const IoProblem& problem : k.run->io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  switch (k.problem) {
    case KinematicProblem::kNone:
      return -1;
    case KinematicProblem::kIo:
      return 2;
    case KinematicProblem::kWorkcellBroken:
      // A workcell that does not parse: its findings say why.
      err << "lightrocks: error: " << k.problem_message << "\n";
      return EmitRun(*k.run, options, "", out, err);
    default:
      err << "lightrocks: error: " << k.problem_message << "\n";
      return 2;
  }
}

}  // namespace

int RunVerifyCommand(const VerifyCommandOptions& options, std::ostream& out, std::ostream& err) {
  const std::optional<KinematicOptions> k_options = ToKinematicOptions(options, err);
  if (!k_options) return 2;
  KinematicResult k = RunVerification(*k_options);
  if (const int code = ProblemExit(k, options.check, out, err); code >= 0) return code;
  return EmitRun(*k.run, options.check,
                 RenderVerifyTables(k.report) + RenderSimulationTable(k.simulations), out, err,
                 ResultsJson(k.report, k.simulations));
}

int RunSimulateCommand(const SimulateCommandOptions& options, std::ostream& out,
                       std::ostream& err) {
  const std::optional<KinematicOptions> k_options = ToKinematicOptions(options.verify, err);
  if (!k_options) return 2;
  KinematicResult k = RunSimulation(*k_options, options.model);
  if (const int code = ProblemExit(k, options.verify.check, out, err); code >= 0) return code;
  const SimulationReport& report = k.simulations.front();
  const std::string tables = k_options->sim.mode == SimOptions::Mode::kExhaustive
                                 ? RenderSimulationTable({report})
                                 : "\n" + RenderTrace(report);
  if (!options.trace.empty() && k.cell->usable()) {
    std::ofstream trace(options.trace, std::ios::binary);
    if (!trace) {
      err << "lightrocks: error: cannot write `" << options.trace << "`\n";
      return 2;
    }
    trace << TraceJsonLines(report, k.cell->joint_names());
  }
  VerifyReport motions;
  motions.motions = report.motions;
  return EmitRun(*k.run, options.verify.check, tables, out, err, ResultsJson(motions, {report}));
}

}  // namespace lr
