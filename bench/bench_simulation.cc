// Exhaustive verification of the shipped LBR case studies in their workcells, as
// `lightrocks verify` runs it: pose checks, then every path simulated and every motion checked.
// Prints one table row per case study; run from the checkout (`build/bench/lr_bench_simulation`).
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "pipeline/check.h"
#include "sim/simulation.h"
#include "verification/verify.h"

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : ".";
  const struct {
    const char* name;
    const char* cell;
    const char* models;
  } studies[] = {
      {"screwing", "models/cells/ScrewCell.workcell", "models/assembly/screwing"},
      {"stacking", "models/cells/StackCell.workcell", "models/assembly/stacking"},
      {"sockets", "models/cells/SocketCell.workcell", "models/assembly/sockets"},
      {"lightbulb", "models/cells/LightbulbCell.workcell", "models/assembly/lightbulb"},
  };
  std::printf("| case study | load + check | cell | poses | simulation | total | states | paths | cut by K "
              "| motions checked | time per motion | findings |\n"
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  int status = 0;
  for (const auto& study : studies) {
    const auto start = Clock::now();
    const std::string cell_path = root + "/" + study.cell;
    auto run = lr::RunCheck(
        lr::CheckOptionsFor({root + "/" + study.models, cell_path}, {root + "/models"}, cell_path));
    const double t_check = Seconds(start);
    const lr::ModelSymbol* workcell = nullptr;
    for (std::size_t i = 0; i < run->models.files.size(); ++i) {
      const lr::ModelSymbol* model = run->symbols->ModelOfFile(i);
      if (model != nullptr && model->kind == lr::ast::ModelKind::kWorkcell &&
          run->models.files[i].requested) {
        workcell = model;
      }
    }
    if (workcell == nullptr) {
      std::fprintf(stderr, "%s: no workcell\n", study.cell);
      return 2;
    }
    std::vector<bool> requested(run->models.sources.size(), false);
    for (const lr::LoadedFile& file : run->models.files) requested[file.id] = file.requested;
    lr::DiagnosticSink sink;
    auto t = Clock::now();
    auto cell = lr::BuildKinematicCell(*run->program, *workcell, run->models.sources, sink, {});
    const double t_cell = Seconds(t);
    t = Clock::now();
    lr::Verify(*run->program, *cell, requested, sink);
    const double t_poses = Seconds(t);
    t = Clock::now();
    std::size_t states = 0, motions = 0;
    std::uint64_t paths = 0, cut = 0;
    double motion_seconds = 0;
    for (const lr::ModelSymbol* model : lr::SimulationRoots(*run->program, requested)) {
      const lr::SimulationReport report =
          lr::Simulate(*run->program, *model, *cell, sink, lr::SimOptions{});
      states += report.states;
      paths += report.paths;
      cut += report.cut_paths;
      motions += report.motions_checked;
      motion_seconds += report.motion_seconds;
    }
    const double t_sim = Seconds(t);
    const double total = Seconds(start);
    const std::size_t findings = sink.diagnostics().size() + run->error_count();
    if (findings != 0) status = 1;
    for (const lr::Diagnostic& d : sink.diagnostics()) {
      std::fprintf(stderr, "%s: %s: %s\n", study.name, std::string(lr::Info(d.code).name).c_str(),
                   d.message.c_str());
    }
    for (const lr::Diagnostic& d : run->diagnostics) {
      std::fprintf(stderr, "%s: %s: %s\n", study.name, std::string(lr::Info(d.code).name).c_str(),
                   d.message.c_str());
    }
    std::printf("| %s | %.3f s | %.3f s | %.3f s | %.3f s | %.3f s | %zu | %llu | %llu | %zu | %.2f ms | %zu |\n",
                study.name, t_check, t_cell, t_poses, t_sim, total, states,
                static_cast<unsigned long long>(paths), static_cast<unsigned long long>(cut), motions,
                motions ? 1000 * motion_seconds / static_cast<double>(motions) : 0.0, findings);
  }
  return status;
}
