// Times each phase of `lightrocks check` (load+parse, symbol table, resolve, net analyses) on
// the given model folders and prints one table row per folder. Not a test: numbers only.
//   lr_bench_phases [--repeat N] DIR...
// Each phase is timed as wall time and as the process's CPU time (all threads): on a shared
// machine the CPU time is the steadier of the two. With --repeat N every folder is checked N
// times and each number is the smallest of the N runs.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/net_analysis.h"
#include "analysis/resolve.h"
#include "frontend/loader.h"
#include "frontend/symbol_table.h"

namespace {

struct Clock {
  double wall = 0;
  double cpu = 0;
};

Clock Now() {
  timespec cpu{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu);
  return {
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(),
      static_cast<double>(cpu.tv_sec) + static_cast<double>(cpu.tv_nsec) * 1e-9};
}

Clock Since(const Clock& start) {
  const Clock now = Now();
  return {now.wall - start.wall, now.cpu - start.cpu};
}

void KeepSmaller(Clock& best, const Clock& run, bool first) {
  best.wall = first ? run.wall : std::min(best.wall, run.wall);
  best.cpu = first ? run.cpu : std::min(best.cpu, run.cpu);
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 1;
  std::vector<std::string> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else {
      inputs.emplace_back(arg);
    }
  }
  std::printf(
      "| input | files | nodes | transitions | load+parse s | symbols s | resolve s | "
      "nets s | total s | nets µs/node | load+parse CPU s | resolve CPU s | nets CPU s |"
      " nets CPU µs/node |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& input : inputs) {
    Clock load, table, resolve, nets;
    std::size_t files = 0, nodes = 0, transitions = 0, errors = 0;
    for (int run = 0; run < repeat; ++run) {
      lr::DiagnosticSink sink;
      lr::LoadOptions options;
      options.paths = {input};
      Clock start = Now();
      lr::ModelSet models = lr::LoadModels(options, sink);
      KeepSmaller(load, Since(start), run == 0);
      start = Now();
      const lr::SymbolTable symbols = lr::SymbolTable::Build(models, sink);
      KeepSmaller(table, Since(start), run == 0);
      start = Now();
      const lr::Program program = lr::Resolve(models, symbols, {}, sink);
      KeepSmaller(resolve, Since(start), run == 0);
      start = Now();
      lr::AnalyzeNets(program, sink);
      KeepSmaller(nets, Since(start), run == 0);
      files = models.files.size();
      nodes = transitions = 0;
      for (const lr::LoadedFile& file : models.files) {
        if (const auto* net = std::get_if<lr::ast::Net>(&file.ast->model)) {
          nodes += net->nodes.size();
          for (const auto& t : net->transitions) transitions += t.from_start ? 1 : t.sources.size();
        }
      }
      errors = sink.ErrorCount();
    }
    const double per_node = nodes ? 1e6 / static_cast<double>(nodes) : 0.0;
    std::printf(
        "| %s | %zu | %zu | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f | %.3f | %.3f |"
        " %.3f | %.2f |\n",
        input.c_str(), files, nodes, transitions, load.wall, table.wall, resolve.wall, nets.wall,
        load.wall + table.wall + resolve.wall + nets.wall, nets.wall * per_node, load.cpu,
        resolve.cpu, nets.cpu, nets.cpu * per_node);
    if (errors > 0) std::printf("(%zu errors in %s)\n", errors, input.c_str());
  }
  return 0;
}
