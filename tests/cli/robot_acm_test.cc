// `lightrocks robot acm` through the binary: the SRDF, the summary, exit codes, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/missing_tool.h"

namespace {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string out;
};

// Runs the binary with `args` (shell words) from the source folder; stderr goes to stdout when
// `merge` is set, else it is dropped.
Result Lightrocks(const std::string& args, bool merge = false) {
  const std::string command =
      "cd '" LR_SOURCE_DIR "' && '" LR_BINARY "' " + args + (merge ? " 2>&1" : " 2>/dev/null");
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kPanda =
    "../shared/robots/example-robot-data/robots/panda_description/urdf/panda.urdf "
    "--package example-robot-data=../shared/robots/example-robot-data";

bool HavePanda() {
  return fs::exists(
      LR_SOURCE_DIR
      "/../shared/robots/example-robot-data/robots/panda_description/urdf/panda.urdf");
}

TEST(RobotAcm, WritesAnSrdfAndASummary) {
  if (!HavePanda()) LR_MISSING_TOOL() << "the shared robot descriptions (../shared/robots) are absent";
  const fs::path srdf = fs::temp_directory_path() / "lr-robot-acm-panda.srdf";
  const Result r = Lightrocks("robot acm " + kPanda + " --samples 2000 -o '" + srdf.string() + "'");
  ASSERT_EQ(r.status, 0) << r.out;
  // With -o the summary goes to stdout.
  EXPECT_NE(r.out.find("robot `panda`: 11 links with geometry"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| Adjacent | "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2000 random configurations (seed 1)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" pairs/s"), std::string::npos) << r.out;
  const std::string text = Read(srdf);
  EXPECT_EQ(text.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<robot name=\"panda\">\n", 0),
            0u)
      << text;
  EXPECT_NE(text.find("  <disable_collisions link1=\"panda_link0\" link2=\"panda_link1\" "
                      "reason=\"Adjacent\"/>\n"),
            std::string::npos)
      << text;
  // The hand and link 7 are one rigid body (fixed joints through the geometry-less link 8).
  EXPECT_NE(text.find("link1=\"panda_hand\" link2=\"panda_link7\" reason=\"Adjacent\""),
            std::string::npos)
      << text;
  EXPECT_EQ(text.substr(text.size() - 9), "</robot>\n");
}

TEST(RobotAcm, TwoRunsGiveTheSameBytes) {
  if (!HavePanda()) LR_MISSING_TOOL() << "the shared robot descriptions (../shared/robots) are absent";
  const Result first = Lightrocks("robot acm " + kPanda + " --samples 1500 --seed 9");
  const Result second = Lightrocks("robot acm " + kPanda + " --samples 1500 --seed 9");
  ASSERT_EQ(first.status, 0);
  ASSERT_EQ(second.status, 0);
  EXPECT_FALSE(first.out.empty());
  EXPECT_EQ(first.out, second.out);  // stdout: the SRDF alone
  EXPECT_EQ(first.out.rfind("<?xml", 0), 0u) << first.out;
}

TEST(RobotAcm, UsageErrorsAreExitCode2WithOneLine) {
  for (const std::string args :
       {"robot acm models --samples abc", "robot acm models --samples 0",
        "robot acm models --samples -3", "robot acm models --seed 1.5", "robot acm",
        "robot acm does/not/exist.urdf", "robot frobnicate"}) {
    const Result r = Lightrocks(args, true);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << "\n" << r.out;
  }
  const Result abc = Lightrocks("robot acm tests/cli/robot_acm_test.cc --samples abc", true);
  EXPECT_NE(abc.out.find("`--samples abc`: expected a whole number"), std::string::npos) << abc.out;
  const Result tool = Lightrocks("robot acm tests/cli/robot_acm_test.cc --tool x.urdf", true);
  EXPECT_EQ(tool.status, 2) << tool.out;
}

TEST(RobotAcm, BrokenUrdfIsLR610AndExitCode1) {
  const fs::path urdf = fs::temp_directory_path() / "lr-robot-acm-broken.urdf";
  std::ofstream(urdf) << "<?xml version=\"1.0\"?>\n<robot name=\"broken\">\n  <link name=\"a\">\n"
                         "</robot>\n";
  const Result r = Lightrocks("robot acm '" + urdf.string() + "'", true);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("error[LR610]: the URDF is not well-formed XML"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("lr-robot-acm-broken.urdf:"), std::string::npos) << r.out;
}

}  // namespace
