#include "pipeline/kinematic.h"

#include <algorithm>
#include <filesystem>

namespace lr {
namespace {

// The check, the workcell and the scenario; false when the run stops before the cell.
bool Prepare(const KinematicOptions& options, KinematicResult& k, DiagnosticSink& sink) {
  k.run = RunCheck(options.check);
  if (k.run->has_fatal_io_problem()) {
    k.problem = KinematicProblem::kIo;
    return false;
  }
  k.workcell = FindWorkcell(*k.run, options.check.workcell);
  if (k.workcell == nullptr) {
    k.problem = k.run->error_count() > 0 ? KinematicProblem::kWorkcellBroken
                                          : KinematicProblem::kNoWorkcell;
    k.problem_message = "`" + options.check.workcell + "` holds no workcell";
    return false;
  }
  if (!options.scenario_path.empty()) {
    std::optional<std::string> text = ReadSource(options.check.overlays, options.scenario_path);
    if (!text) {
      k.problem = KinematicProblem::kScenarioUnreadable;
      k.problem_message = "cannot read scenario `" + options.scenario_path + "`";
      return false;
    }
    const FileId file = k.run->models.sources.Add(options.scenario_path, std::move(*text));
    k.scenario = ParseScenario(k.run->models.sources, file, sink);
  }
  return true;
}

// Which source files are checked: the requested ones and the workcell with its robot files.
std::vector<bool> RequestedFiles(const KinematicResult& k) {
  std::vector<bool> requested(k.run->models.sources.size(), false);
  for (const LoadedFile& file : k.run->models.files) requested[file.id] = file.requested;
  requested[k.run->models.files[k.workcell->file_index].id] = true;
  return requested;
}

SimOptions SimOptionsOf(const KinematicOptions& options, const KinematicResult& k) {
  SimOptions sim = options.sim;
  if (k.scenario) {
    sim.mode = SimOptions::Mode::kScenario;
    sim.scenario = &*k.scenario;
  }
  return sim;
}

bool IsNet(ast::ModelKind kind) {
  return kind == ast::ModelKind::kSkill || kind == ast::ModelKind::kTask ||
         kind == ast::ModelKind::kProcess;
}

}  // namespace

std::vector<std::string> MeshFolders(const CheckOptions& check) {
  namespace fs = std::filesystem;
  std::vector<std::string> folders = check.roots;
  for (const std::string& path : check.paths) {
    folders.push_back(fs::is_directory(path) ? path : fs::path(path).parent_path().string());
  }
  return folders;
}

KinematicOptions KinematicOptionsFor(std::vector<std::string> paths, std::vector<std::string> roots,
                                     std::string workcell) {
  KinematicOptions options;
  options.check = CheckOptionsFor(std::move(paths), std::move(roots), std::move(workcell));
  options.verify.model_roots = MeshFolders(options.check);
  return options;
}

KinematicResult RunVerification(const KinematicOptions& options) {
  KinematicResult k;
  DiagnosticSink sink(options.check.error_limit);
  if (Prepare(options, k, sink)) {
    std::vector<bool> requested = RequestedFiles(k);
    k.cell = BuildKinematicCell(*k.run->program, *k.workcell, k.run->models.sources, sink,
                                options.verify);
    requested.resize(k.run->models.sources.size(), false);  // robot files the cell read
    k.report = Verify(*k.run->program, *k.cell, requested, sink);
    if (k.cell->usable()) {
      const SimOptions sim = SimOptionsOf(options, k);
      for (const ModelSymbol* root : SimulationRoots(*k.run->program, requested)) {
        k.simulations.push_back(Simulate(*k.run->program, *root, *k.cell, sink, sim));
        for (MotionRow& row : k.simulations.back().motions) k.report.motions.push_back(row);
      }
    }
  }
  if (k.run) AdoptFindings(*k.run, sink.Take(), options.check);
  return k;
}

KinematicResult RunSimulation(const KinematicOptions& options, const std::string& model) {
  KinematicResult k;
  DiagnosticSink sink(options.check.error_limit);
  if (Prepare(options, k, sink)) {
    const ModelSymbol* root = nullptr;
    if (const auto index = FindLoadedFile(k.run->models, model)) {
      root = k.run->symbols->ModelOfFile(*index);
    }
    for (const ModelSymbol& candidate : k.run->symbols->models()) {
      if (root == nullptr && (candidate.qualified_name == model || candidate.name == model)) {
        root = &candidate;
      }
    }
    if (root == nullptr || !IsNet(root->kind)) {
      k.problem = KinematicProblem::kNoSuchModel;
      k.problem_message = "`" + model + "` is no process, task or skill among the loaded models";
    } else {
      k.cell = BuildKinematicCell(*k.run->program, *k.workcell, k.run->models.sources, sink,
                                  options.verify);
      SimOptions sim = SimOptionsOf(options, k);
      sim.trace = true;
      SimulationReport report;
      if (k.cell->usable()) report = Simulate(*k.run->program, *root, *k.cell, sink, sim);
      k.report.motions = report.motions;
      k.simulations.push_back(std::move(report));
    }
  }
  if (k.run) AdoptFindings(*k.run, sink.Take(), options.check);
  return k;
}

std::optional<std::map<std::string, double>> SimulatedActionDurations(
    CheckRun& run, const std::string& workcell_path, int max_cycles, DiagnosticSink& sink) {
  const ModelSymbol* workcell = FindWorkcell(run, workcell_path);
  if (workcell == nullptr) return std::nullopt;
  std::map<std::string, double> durations;
  VerifyOptions verify;
  std::unique_ptr<KinematicCell> cell =
      BuildKinematicCell(*run.program, *workcell, run.models.sources, sink, verify);
  if (!cell->usable()) return durations;
  SimOptions sim;
  sim.max_cycles = std::max(1, max_cycles);
  DiagnosticSink scratch;
  for (const ModelSymbol& model : run.symbols->models()) {
    if (!IsNet(model.kind) || !run.models.files[model.file_index].requested) continue;
    const SimulationReport report = Simulate(*run.program, model, *cell, scratch, sim);
    for (const auto& [path, measured] : report.action_durations) {
      if (measured.second > 0) {
        durations[model.name + "/" + path] = measured.first / static_cast<double>(measured.second);
      }
    }
  }
  return durations;
}

DurationSource SimulatedDurations(std::string workcell_path, int max_cycles) {
  return [workcell_path = std::move(workcell_path), max_cycles](CheckRun& run, DiagnosticSink& sink) {
    return SimulatedActionDurations(run, workcell_path, max_cycles, sink);
  };
}

}  // namespace lr
