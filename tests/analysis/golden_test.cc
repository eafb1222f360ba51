// Golden diagnostics: every folder under tests/golden/cases is a model root whose expected
// findings (path:line:col: severity[code]) are in expected.txt beside the models. Run with
// LR_UPDATE_GOLDEN=1 to rewrite the expectations deliberately.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/driver.h"
#include "reports/location.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

const fs::path kCases = fs::path(LR_SOURCE_DIR) / "tests/golden/cases";
const fs::path kLibrary = fs::path(LR_SOURCE_DIR) / "tests/golden/lib";

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string Findings(const fs::path& case_dir) {
  CheckOptions options;
  options.paths = {case_dir.string()};
  options.roots = {case_dir.string(), kLibrary.string()};
  if (fs::exists(case_dir / "workcell.txt")) {
    std::string workcell = ReadAll(case_dir / "workcell.txt");
    while (!workcell.empty() && (workcell.back() == '\n' || workcell.back() == ' ')) {
      workcell.pop_back();
    }
    options.workcell = (case_dir / workcell).string();
  }
  auto run = RunCheck(options);
  std::string out;
  for (const IoProblem& problem : run->io_problems) out += "io: " + problem.message + "\n";
  const std::string prefix = case_dir.string() + "/";
  for (const Diagnostic& d : run->diagnostics) {
    std::string location = FormatLocation(run->models.sources, d.span);
    if (location.rfind(prefix, 0) == 0) location = location.substr(prefix.size());
    out += location + ": " + std::string(SeverityName(d.severity)) + "[" +
           std::string(Info(d.code).name) + "]";
    if (!d.witness.empty()) {
      out += " witness: start";
      for (const WitnessStep& step : d.witness) out += " -> " + step.label;
    }
    out += "\n";
  }
  return out;
}

class GoldenTest : public testing::TestWithParam<std::string> {};

TEST_P(GoldenTest, FindingsMatchExpected) {
  const fs::path case_dir = kCases / GetParam();
  const std::string actual = Findings(case_dir);
  const fs::path expected_file = case_dir / "expected.txt";
  if (std::getenv("LR_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(expected_file, std::ios::binary) << actual;
    GTEST_SKIP() << "updated " << expected_file;
  }
  ASSERT_TRUE(fs::exists(expected_file)) << "missing " << expected_file;
  EXPECT_EQ(ReadAll(expected_file), actual);
}

TEST_P(GoldenTest, OutputIsDeterministic) {
  const fs::path case_dir = kCases / GetParam();
  EXPECT_EQ(Findings(case_dir), Findings(case_dir));
}

std::vector<std::string> CaseNames() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kCases)) {
    if (entry.is_directory()) names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Cases, GoldenTest, testing::ValuesIn(CaseNames()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

// Carbon's coverage test: every code the frontend and resolver own has a golden case whose name
// starts with it, and the case's findings contain the code.
TEST(GoldenCoverage, EveryFrontendCodeHasACase) {
  const std::vector<std::string> names = CaseNames();
  for (const CodeInfo& info : AllCodes()) {
    const std::string code(info.name);
    if (code > "LR409") continue;
    std::string lower = code;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    bool found = false;
    for (const std::string& name : names) {
      if (name.rfind(lower, 0) == 0 && Findings(kCases / name).find("[" + code + "]") !=
                                           std::string::npos) {
        found = true;
      }
    }
    EXPECT_TRUE(found) << "no golden case shows " << code;
  }
}

}  // namespace
}  // namespace lr
