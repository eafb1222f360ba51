// libFuzzer target: any bytes as a scenario file (`--scenario`, sim/scenario.h).
#include <cstddef>
#include <cstdint>

#include "sim/scenario.h"
#include "tests/fuzz/fuzz_invariants.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lr;
  SourceManager sources;
  const FileId file =
      sources.Add("fuzz.scenario", std::string(reinterpret_cast<const char*>(data), size));
  DiagnosticSink sink;
  const Scenario scenario = ParseScenario(sources, file, sink);
  fuzz::CheckSpans(sink.diagnostics(), sources);
  for (const ScenarioLine& line : scenario.lines) {
    fuzz::CheckSpan(line.span, sources, "a scenario line's span lies in the file");
    fuzz::CheckSpan(line.outcome_span, sources, "an outcome's span lies in the file");
    fuzz::Require(!line.path.empty() && !line.outcome.empty(), "a line names a path and outcome");
  }
  return 0;
}
