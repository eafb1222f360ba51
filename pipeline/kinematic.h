#pragma once
/// `verify` and `simulate` as functions of options and (possibly in-memory) sources, returning
/// one typed result that the command line, the language server and the tests render or inspect:
/// check → the workcell's kinematic cell, built once → taught poses and bindings → every motion
/// on every simulated path. Nothing here writes to a stream.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/analyze.h"
#include "pipeline/check.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "verification/kinematic_cell.h"
#include "verification/verify.h"
#include "verification/verify_options.h"

namespace lr {

struct KinematicOptions {
  CheckOptions check;   // check.workcell is the workcell
  VerifyOptions verify;  // tolerances in SI units
  SimOptions sim;        // mode and K; `scenario` is set from `scenario_path`
  std::string scenario_path;  // a scenario file (kScenario), read through check.overlays too
};

/// The folders that meshes a robot description reaches by a relative path may lie in, as
/// `verify` sets them: the model roots, and the checked folders (a checked file's folder).
std::vector<std::string> MeshFolders(const CheckOptions& check);

/// Options for verifying `paths` against `roots` in the workcell at `workcell`, with the mesh
/// folders set (MeshFolders) and everything else at its default.
KinematicOptions KinematicOptionsFor(std::vector<std::string> paths, std::vector<std::string> roots,
                                     std::string workcell);

/// Why a kinematic run did not get to the workcell; kNone when it did.
enum class KinematicProblem {
  kNone,
  kIo,                // a fatal I/O problem of the check (in run->io_problems)
  kNoWorkcell,        // the workcell file is not loaded or holds no workcell
  kWorkcellBroken,    // it holds a workcell that does not parse: the run's findings say why
  kScenarioUnreadable,
  kNoSuchModel,       // simulate: the model is no loaded process, task or skill
};

struct KinematicResult {
  std::unique_ptr<CheckRun> run;  // with the findings of every phase adopted, sorted
  KinematicProblem problem = KinematicProblem::kNone;
  std::string problem_message;    // one line, for the problems other than kIo
  const ModelSymbol* workcell = nullptr;
  std::unique_ptr<KinematicCell> cell;  // null when the run did not get to the workcell
  std::optional<Scenario> scenario;
  VerifyReport report;            // poses; motions of every simulation
  std::vector<SimulationReport> simulations;

  bool ok() const { return problem == KinematicProblem::kNone; }
};

/// `verify`: the taught poses and bindings of the requested models, and every motion on every
/// path of the models no other requested model uses.
KinematicResult RunVerification(const KinematicOptions& options);

/// `simulate`: the one model `model` (a loaded file, or a qualified or simple model name),
/// traced. Its motions are `report.motions`, its run `simulations[0]`.
KinematicResult RunSimulation(const KinematicOptions& options, const std::string& model);

/// Mean action durations by instance path (`Root/task/skill/action`), measured by simulating
/// the requested nets of `run` exhaustively in the workcell at `workcell_path` (for `analyze
/// --workcell`). Findings of the simulation are not kept: they belong to `verify`. Returns
/// nullopt when that file holds no workcell.
std::optional<std::map<std::string, double>> SimulatedActionDurations(
    CheckRun& run, const std::string& workcell_path, int max_cycles, DiagnosticSink& sink);

/// SimulatedActionDurations in the workcell at `workcell_path` as the analysis's source of
/// durations (RunAnalysis, `analyze --workcell`).
DurationSource SimulatedDurations(std::string workcell_path, int max_cycles);

}  // namespace lr
