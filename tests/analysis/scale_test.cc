// Large nets: 100,000 nodes and 1,000,000 transitions are analysed without deep recursion.
// Not in the sanitizer run (it would take minutes there), see tests/CMakeLists.txt.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pipeline/check.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

TEST(Scale, HundredThousandNodesAndAMillionTransitions) {
  const fs::path dir = fs::temp_directory_path() / "lr-scale";
  fs::remove_all(dir);
  fs::create_directories(dir / "demo");
  {
    std::ofstream action(dir / "demo/Step.action");
    action << "package demo;\n\nimport robot.Robot;\n\naction Step {\n  parameters {\n"
              "    Gripper gripper;\n  }\n  execution {\n    gripper.open();\n  }\n";
    for (int e = 0; e < 10; ++e) action << "  exit e" << e << ": gripper.holding();\n";
    action << "}\n";
  }
  constexpr int kNodes = 100000;
  {
    std::ofstream net(dir / "demo/Long.skill");
    net << "package demo;\n\nskill Long {\n  outcomes done;\n\n";
    for (int i = 0; i < kNodes; ++i) net << "  Step n" << i << ";\n";
    net << "\n  start -> n0;\n";
    // A long chain (deep for any recursive search) with back edges: e0 goes forward, the other
    // exits jump back, so everything is one big cycle with a single way out at the end.
    for (int i = 0; i < kNodes; ++i) {
      net << "  n" << i << ":e0 -> " << (i + 1 < kNodes ? "n" + std::to_string(i + 1) : "done")
          << ";\n";
      for (int e = 1; e < 10; ++e) net << "  n" << i << ":e" << e << " -> n" << (i / e) << ";\n";
    }
    net << "}\n";
  }
  auto run = RunCheck(CheckOptionsFor({dir.string()},
                                      {dir.string(), LR_SOURCE_DIR "/tests/golden/lib"}));
  std::size_t errors = 0, cycles = 0;
  for (const Diagnostic& d : run->diagnostics) {
    if (d.severity == Severity::kError) ++errors;
    if (d.code == Code::LR409) ++cycles;
  }
  EXPECT_EQ(errors, 0u);
  EXPECT_EQ(cycles, 1u);  // one strongly connected component
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lr
