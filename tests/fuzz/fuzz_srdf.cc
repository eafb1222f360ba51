// libFuzzer target: any bytes as the SRDF of the test robot `arm_hand` (loaded once), through
// the SRDF step of the robot description loader (LoadSrdf): `<disable_collisions>` and
// `<group_state>` against the robot's links and joints, read from memory (fuzz_robot.h).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "tests/fuzz/fuzz_robot.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lr;
  static const std::string srdf = fuzz::kHandDescription + "/srdf/fuzz.srdf";
  static SourceOverlays overlays;
  static const verification::UrdfOptions options = [] {
    verification::UrdfOptions o = fuzz::FuzzOptions(overlays);
    o.tip_link = "flange";  // the arm's chain; the hand's fingers branch off it
    o.srdf_path = srdf;
    return o;
  }();
  static const verification::RobotModel robot = [] {
    SourceManager sources;
    DiagnosticSink sink;
    verification::UrdfOptions without_srdf = options;
    without_srdf.srdf_path.clear();
    auto model = verification::LoadUrdf(fuzz::kHandDescription + "/urdf/arm_hand.urdf",
                                        without_srdf, sources, sink, Span{});
    for (const Diagnostic& d : sink.diagnostics()) std::fprintf(stderr, "%s\n", d.message.c_str());
    fuzz::Require(model.has_value() && sink.ErrorCount() == 0, "the test robot loads");
    return *model;
  }();
  overlays.Set(srdf, std::string(reinterpret_cast<const char*>(data), size));
  verification::RobotModel model = robot;
  SourceManager sources;
  DiagnosticSink sink;
  verification::LoadSrdf(options, sources, sink, model);
  fuzz::CheckSpans(sink.diagnostics(), sources);
  fuzz::CheckModelIndices(model);
  for (const verification::NamedState& state : model.named_states) {
    for (const auto& [joint, value] : state.values) {
      fuzz::Require(model.FindJoint(joint) >= 0 && std::isfinite(value),
                    "a group state gives known joints finite values");
    }
  }
  return 0;
}
