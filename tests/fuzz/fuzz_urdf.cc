// libFuzzer target: any bytes as a URDF through the robot description loader (LoadUrdf), from
// memory: the input stands in for `urdf/fuzz.urdf` of the test robots' description package, so
// relative and `package://` mesh paths reach its meshes and nothing else on disk (fuzz_robot.h).
// An input of even length loads as a robot (a chain to choose), one of odd length as a tool (no
// chain): both kinds of loading are fuzzed at the cost of one.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_robot.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lr;
  static const std::string path = fuzz::kHandDescription + "/urdf/fuzz.urdf";
  static SourceOverlays overlays;
  static const verification::UrdfOptions base = fuzz::FuzzOptions(overlays);
  overlays.Set(path, std::string(reinterpret_cast<const char*>(data), size));
  verification::UrdfOptions options = base;
  options.chain = size % 2 == 0;
  SourceManager sources;
  DiagnosticSink sink;
  const auto model = verification::LoadUrdf(path, options, sources, sink, Span{});
  fuzz::CheckSpans(sink.diagnostics(), sources);
  if (model) fuzz::CheckModelIndices(*model);
  return 0;
}
