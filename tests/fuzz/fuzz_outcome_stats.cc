// libFuzzer target: any bytes as outcome statistics (`analyze --outcome-stats`, CSV,
// analysis/outcome_stats.h), used by the probabilistic analysis of the shipped screwing process
// (checked once, in memory: fuzz_models.h). Solved distributions must stay distributions.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "analysis/outcome_stats.h"
#include "analysis/probability.h"
#include "tests/fuzz/fuzz_invariants.h"
#include "tests/fuzz/fuzz_models.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lr;
  const fuzz::CheckedLibrary& library = fuzz::TheCheckedLibrary();
  SourceManager sources;
  const FileId file =
      sources.Add("outcome-stats.csv", std::string(reinterpret_cast<const char*>(data), size));
  DiagnosticSink sink;
  const OutcomeStats stats = ParseOutcomeStats(sources, file, sink);
  fuzz::CheckSpans(sink.diagnostics(), sources);
  for (const auto& [path, counts] : stats.by_path) {
    fuzz::Require(!path.empty(), "a statistics line names a path");
    for (const OutcomeCount& count : counts) {
      fuzz::CheckSpan(count.span, sources, "a statistics line's span lies in the file");
    }
  }
  ProbabilityOptions options;
  options.stats = &stats;
  ProbabilityAnalysis analysis(*library.program, sink, options);
  const NetProbabilities& result = analysis.Analyze(*library.process);
  if (result.solved) {
    double total = result.stuck + result.livelock;
    for (const auto& [outcome, p] : result.outcomes) {
      fuzz::Require(std::isfinite(p) && p >= -1e-9 && p <= 1 + 1e-9,
                    "an outcome's probability is in [0, 1]");
      total += p;
    }
    fuzz::Require(std::fabs(total - 1) < 1e-6, "the outcome probabilities add up to 1");
  }
  return 0;
}
