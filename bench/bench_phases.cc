// Times each phase of `lightrocks check` (load+parse, symbol table, resolve, net analyses) on
// the given model folders and prints one table row per folder. Not a test: numbers only.
//   lr_bench_phases DIR...
#include <chrono>
#include <cstdio>
#include <string>

#include "analysis/net_analysis.h"
#include "analysis/resolve.h"
#include "frontend/loader.h"
#include "frontend/symbol_table.h"

namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::printf("| input | files | nodes | transitions | load+parse s | symbols s | resolve s | "
              "nets s | total s | nets µs/node |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int i = 1; i < argc; ++i) {
    lr::DiagnosticSink sink;
    lr::LoadOptions options;
    options.paths = {argv[i]};
    auto start = std::chrono::steady_clock::now();
    lr::ModelSet models = lr::LoadModels(options, sink);
    const double load = Seconds(start);
    start = std::chrono::steady_clock::now();
    const lr::SymbolTable symbols = lr::SymbolTable::Build(models, sink);
    const double table = Seconds(start);
    start = std::chrono::steady_clock::now();
    const lr::Program program = lr::Resolve(models, symbols, {}, sink);
    const double resolve = Seconds(start);
    start = std::chrono::steady_clock::now();
    lr::AnalyzeNets(program, sink);
    const double nets = Seconds(start);
    std::size_t nodes = 0, transitions = 0;
    for (const lr::LoadedFile& file : models.files) {
      if (const auto* net = std::get_if<lr::ast::Net>(&file.ast->model)) {
        nodes += net->nodes.size();
        for (const auto& t : net->transitions) transitions += t.from_start ? 1 : t.sources.size();
      }
    }
    std::printf("| %s | %zu | %zu | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f |\n", argv[i],
                models.files.size(), nodes, transitions, load, table, resolve, nets,
                load + table + resolve + nets, nodes ? nets * 1e6 / static_cast<double>(nodes) : 0.0);
    if (sink.ErrorCount() > 0) std::printf("(%zu errors in %s)\n", sink.ErrorCount(), argv[i]);
  }
  return 0;
}
