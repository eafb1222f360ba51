// `lightrocks verify` and `lightrocks simulate`: the workcell is built once; `Verify` checks
// the taught poses and bindings, and the simulation checks every motion on every path.
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <fstream>
#include <numbers>
#include <ostream>

#include "cli/commands.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "sim/trace.h"
#include "verification/verify.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

// What both commands share: the checked models, the workcell and the options.
struct KinematicRun {
  std::unique_ptr<CheckRun> run;
  const ModelSymbol* workcell = nullptr;
  VerifyOptions verify;
  SimOptions sim;
  std::optional<Scenario> scenario;
  std::vector<bool> requested;
};

// Returns 0, the exit code of a usage or I/O problem, or -1 when the run's findings (a
// workcell that does not parse) are to be shown instead.
int Prepare(const VerifyCommandOptions& options, KinematicRun& k, DiagnosticSink& sink,
            std::ostream& err) {
  k.run = RunCheck(options.check.check);
  for (const IoProblem& problem : k.run->io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  if (k.run->has_fatal_io_problem()) return 2;
  k.workcell = FindWorkcell(*k.run, options.check.check.workcell);
  if (k.workcell == nullptr) {
    err << "lightrocks: error: `" << options.check.check.workcell << "` holds no workcell\n";
    // A workcell that does not parse: its findings say why.
    if (k.run->error_count() > 0) return -1;
    return 2;
  }
  std::optional<VerifyOptions> verify = ToVerifyOptions(options, err);
  if (!verify) return 2;
  k.verify = std::move(*verify);
  if (options.max_cycles < 1) {
    err << "lightrocks: error: `--max-cycles` must be at least 1\n";
    return 2;
  }
  k.sim.max_cycles = options.max_cycles;
  if (!options.scenario.empty()) {
    std::ifstream in(options.scenario, std::ios::binary);
    if (!in) {
      err << "lightrocks: error: cannot read scenario `" << options.scenario << "`\n";
      return 2;
    }
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const FileId file = k.run->models.sources.Add(options.scenario, std::move(text));
    k.scenario = ParseScenario(k.run->models.sources, file, sink);
    k.sim.mode = SimOptions::Mode::kScenario;
    k.sim.scenario = &*k.scenario;
  } else if (options.explore == "first") {
    k.sim.mode = SimOptions::Mode::kFirst;
  } else if (options.explore == "exhaustive") {
    k.sim.mode = SimOptions::Mode::kExhaustive;
  } else {
    err << "lightrocks: error: `--explore " << options.explore
        << "`: expected `exhaustive` or `first` (or give `--scenario FILE`)\n";
    return 2;
  }
  k.requested.assign(k.run->models.sources.size(), false);
  for (const LoadedFile& file : k.run->models.files) k.requested[file.id] = file.requested;
  // The workcell's own findings (and its robot files) are reported too.
  k.requested[k.run->models.files[k.workcell->file_index].id] = true;
  return 0;
}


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
              {"verdict", row.verdict},
              {"joints", std::move(joints)},
              {"solved_from", row.solved_from},
              {"clearance", std::isfinite(row.clearance) ? Json(row.clearance) : Json()},
              {"closest", row.closest}};
    if (row.verdict == "collides") pose["penetration"] = row.penetration;
    poses.push_back(std::move(pose));
  }
  Json motions = Json::array();
  for (const MotionRow& row : verify.motions) {
    motions.push_back(Json{{"action", row.where}, {"from", row.from}, {"to", row.to},
                           {"kind", row.kind}, {"held", row.held.empty() ? Json() : Json(row.held)},
                           {"verdict", row.verdict}, {"states_checked", row.samples},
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

DurationProvider SimulatedDurations(const VerifyCommandOptions& options, std::ostream& err) {
  return [options, &err](CheckRun& run, DiagnosticSink& sink, bool& ok) {
    std::map<std::string, double> durations;
    const ModelSymbol* workcell = FindWorkcell(run, options.check.check.workcell);
    if (workcell == nullptr) {
      err << "lightrocks: error: `" << options.check.check.workcell
          << "` holds no workcell (give it among the paths too)\n";
      ok = false;
      return durations;
    }
    VerifyOptions verify;
    std::unique_ptr<KinematicCell> cell =
        BuildKinematicCell(*run.program, *workcell, run.models.sources, sink, verify);
    if (!cell->usable()) return durations;
    SimOptions sim;
    sim.max_cycles = std::max(1, options.max_cycles);
    // Findings of the simulation belong to `verify`; here only the durations are wanted.
    DiagnosticSink scratch;
    for (const ModelSymbol& model : run.symbols->models()) {
      const bool net = model.kind == ast::ModelKind::kSkill || model.kind == ast::ModelKind::kTask ||
                       model.kind == ast::ModelKind::kProcess;
      if (!net || !run.models.files[model.file_index].requested) continue;
      const SimulationReport report = Simulate(*run.program, model, *cell, scratch, sim);
      for (const auto& [path, measured] : report.action_durations) {
        if (measured.second > 0) {
          durations[model.name + "/" + path] = measured.first / static_cast<double>(measured.second);
        }
      }
    }
    return durations;
  };
}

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
  verify.min_clearance = options.min_clearance_mm / 1000;
  verify.joint_limit_margin = options.joint_limit_margin_deg * std::numbers::pi / 180;
  verify.resolution = options.resolution_mm / 1000;
  verify.plan_iterations = options.plan_iterations;
  for (const std::string& package : options.packages) {
    const auto eq = package.find('=');
    if (eq == std::string::npos || eq == 0) {
      err << "lightrocks: error: `--package " << package << "`: expected NAME=DIR\n";
      return std::nullopt;
    }
    verify.packages.push_back({package.substr(0, eq), package.substr(eq + 1)});
  }
  // Meshes reached by relative paths may lie in the model roots and the checked folders.
  verify.model_roots = options.check.check.roots;
  for (const std::string& path : options.check.check.paths) {
    verify.model_roots.push_back(fs::is_directory(path) ? path : fs::path(path).parent_path().string());
  }
  return verify;
}

int RunVerifyCommand(const VerifyCommandOptions& options, std::ostream& out, std::ostream& err) {
  KinematicRun k;
  DiagnosticSink sink;
  if (const int code = Prepare(options, k, sink, err); code != 0) {
    return code < 0 ? EmitRun(*k.run, options.check, "", out, err) : code;
  }
  std::unique_ptr<KinematicCell> cell =
      BuildKinematicCell(*k.run->program, *k.workcell, k.run->models.sources, sink, k.verify);
  VerifyReport report = Verify(*k.run->program, *cell, k.requested, sink);
  std::vector<SimulationReport> simulations;
  if (cell->usable()) {
    for (const ModelSymbol* root : SimulationRoots(*k.run->program, k.requested)) {
      simulations.push_back(Simulate(*k.run->program, *root, *cell, sink, k.sim));
      for (MotionRow& row : simulations.back().motions) report.motions.push_back(std::move(row));
    }
  }
  AdoptFindings(*k.run, sink.Take(), options.check.check);
  return EmitRun(*k.run, options.check,
                 RenderVerifyTables(report) + RenderSimulationTable(simulations), out, err,
                 ResultsJson(report, simulations));
}

int RunSimulateCommand(const SimulateCommandOptions& options, std::ostream& out,
                       std::ostream& err) {
  KinematicRun k;
  DiagnosticSink sink;
  if (const int code = Prepare(options.verify, k, sink, err); code != 0) {
    return code < 0 ? EmitRun(*k.run, options.verify.check, "", out, err) : code;
  }
  // The model: a loaded file, or a qualified or simple model name.
  const ModelSymbol* root = nullptr;
  if (const auto index = FindLoadedFile(k.run->models, options.model)) {
    root = k.run->symbols->ModelOfFile(*index);
  }
  for (const ModelSymbol& model : k.run->symbols->models()) {
    if (root == nullptr && (model.qualified_name == options.model || model.name == options.model)) {
      root = &model;
    }
  }
  if (root == nullptr || root->kind == ast::ModelKind::kAction ||
      root->kind == ast::ModelKind::kClassDiagram || root->kind == ast::ModelKind::kWorkcell) {
    err << "lightrocks: error: `" << options.model
        << "` is no process, task or skill among the loaded models\n";
    return 2;
  }
  std::unique_ptr<KinematicCell> cell =
      BuildKinematicCell(*k.run->program, *k.workcell, k.run->models.sources, sink, k.verify);
  SimOptions sim = k.sim;
  sim.trace = true;
  SimulationReport report;
  if (cell->usable()) report = Simulate(*k.run->program, *root, *cell, sink, sim);
  std::string tables;
  if (sim.mode == SimOptions::Mode::kExhaustive) {
    tables = RenderSimulationTable({report});
  } else {
    tables = "\n" + RenderTrace(report);
  }
  if (!options.trace.empty() && cell->usable()) {
    std::ofstream trace(options.trace, std::ios::binary);
    if (!trace) {
      err << "lightrocks: error: cannot write `" << options.trace << "`\n";
      return 2;
    }
    trace << TraceJsonLines(report, cell->joint_names());
  }
  AdoptFindings(*k.run, sink.Take(), options.verify.check.check);
  VerifyReport motions;
  motions.motions = report.motions;
  return EmitRun(*k.run, options.verify.check, tables, out, err, ResultsJson(motions, {report}));
}

}  // namespace lr
