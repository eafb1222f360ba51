// Golden diagnostics: every folder under tests/golden/cases is a model root whose expected
// findings are in expected.txt beside the models, in full as `lightrocks` prints them (location,
// severity, code, message, source line with carets, notes, witness, help; paths relative to
// the case, the library as `lib/…`). A case may have a `golden.toml` that runs more than
// `check` (tests/golden/README.md):
//
//   workcell = "cells/Cell.workcell"  # `check --workcell`: taught poses must exist (LR109)
//   verify = true                     # and `verify` in that workcell: poses, every simulated path
//   scenario = "run.scenario"         # follow this scenario instead of every path
//   max_states = 100                  # stop the exploration there (LR615)
//
// Regenerate the expectations deliberately with tools/update-goldens.sh, then review the diff.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "pipeline/check.h"
#include "reports/location.h"
#include "reports/text_report.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "tests/analysis/golden.h"
#include "verification/verify.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

const fs::path kGolden = fs::path(LR_SOURCE_DIR) / "tests/golden";
const fs::path kCases = kGolden / "cases";
const fs::path kLibrary = kGolden / "lib";

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void ReplaceAll(std::string& text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
}

struct CaseOptions {
  std::string workcell;  // relative to the case
  bool verify = false;
  std::string scenario;  // relative to the case
  std::optional<std::size_t> max_states;
};

CaseOptions ReadCaseOptions(const fs::path& case_dir) {
  CaseOptions options;
  const fs::path file = case_dir / "golden.toml";
  if (!fs::exists(file)) return options;
  toml::table table;
  try {
    table = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    ADD_FAILURE() << file << ": " << e.description();
    return options;
  }
  for (const auto& [key, value] : table) {
    if (key == "workcell" && value.is_string()) {
      options.workcell = value.value_or(std::string());
    } else if (key == "verify" && value.is_boolean()) {
      options.verify = value.value_or(false);
    } else if (key == "scenario" && value.is_string()) {
      options.scenario = value.value_or(std::string());
    } else if (key == "max_states" && value.is_integer() && value.value_or(0) > 0) {
      options.max_states = static_cast<std::size_t>(value.value_or(0));
    } else {
      ADD_FAILURE() << file << ": unknown key or wrong type `" << key << "`";
    }
  }
  if ((options.verify || !options.scenario.empty() || options.max_states) &&
      options.workcell.empty()) {
    ADD_FAILURE() << file << ": `verify`, `scenario` and `max_states` need a `workcell`";
  }
  return options;
}

// As `lightrocks verify` (cli/verify_command.cc): the workcell built once, its poses and
// bindings checked, every simulation root simulated in it.
void VerifyCase(CheckRun& run, const fs::path& case_dir, const CaseOptions& options,
                const CheckOptions& check) {
  const fs::path wanted = (case_dir / options.workcell).lexically_normal();
  const ModelSymbol* workcell = nullptr;
  for (std::size_t i = 0; i < run.models.files.size(); ++i) {
    if (fs::path(run.models.files[i].display_path).lexically_normal() != wanted) continue;
    const ModelSymbol* model = run.symbols->ModelOfFile(i);
    if (model != nullptr && model->kind == ast::ModelKind::kWorkcell) workcell = model;
  }
  if (workcell == nullptr) {
    ADD_FAILURE() << wanted << " holds no workcell";
    return;
  }
  DiagnosticSink sink;
  SimOptions sim;
  std::optional<Scenario> scenario;
  if (!options.scenario.empty()) {
    const fs::path path = case_dir / options.scenario;
    const FileId file = run.models.sources.Add(path.string(), ReadAll(path));
    scenario = ParseScenario(run.models.sources, file, sink);
    sim.mode = SimOptions::Mode::kScenario;
    sim.scenario = &*scenario;
  }
  if (options.max_states) sim.max_states = *options.max_states;
  VerifyOptions verify;
  verify.model_roots = check.roots;
  std::vector<bool> requested(run.models.sources.size(), false);
  for (const LoadedFile& file : run.models.files) requested[file.id] = file.requested;
  auto cell = BuildKinematicCell(*run.program, *workcell, run.models.sources, sink, verify);
  Verify(*run.program, *cell, requested, sink);
  if (cell->usable()) {
    for (const ModelSymbol* root : SimulationRoots(*run.program, requested)) {
      Simulate(*run.program, *root, *cell, sink, sim);
    }
  }
  AdoptFindings(run, sink.Take(), check);
}

std::string FindingsIn(const fs::path& case_dir) {
  const CaseOptions case_options = ReadCaseOptions(case_dir);
  CheckOptions options;
  options.paths = {case_dir.string()};
  options.roots = {case_dir.string(), kLibrary.string()};
  if (!case_options.workcell.empty()) {
    options.workcell = (case_dir / case_options.workcell).string();
  }
  auto run = RunCheck(options);
  if (case_options.verify) VerifyCase(*run, case_dir, case_options, options);
  std::string out;
  for (const IoProblem& problem : run->io_problems) out += "io: " + problem.message + "\n";
  out += RenderText(run->diagnostics, run->models.sources);
  ReplaceAll(out, case_dir.string() + "/", "");
  ReplaceAll(out, kGolden.string() + "/", "");
  return out;
}

class GoldenTest : public testing::TestWithParam<std::string> {};

TEST_P(GoldenTest, FindingsMatchExpected) {
  const fs::path case_dir = kCases / GetParam();
  const std::string actual = FindingsIn(case_dir);
  const fs::path expected_file = case_dir / "expected.txt";
  if (std::getenv("LR_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(expected_file, std::ios::binary) << actual;
    GTEST_SKIP() << "updated " << expected_file;
  }
  ASSERT_TRUE(fs::exists(expected_file)) << "missing " << expected_file;
  EXPECT_EQ(ReadAll(expected_file), actual)
      << "if the change is intended: tools/update-goldens.sh, then review the diff";
}

TEST_P(GoldenTest, OutputIsDeterministic) {
  const fs::path case_dir = kCases / GetParam();
  EXPECT_EQ(FindingsIn(case_dir), FindingsIn(case_dir));
}

}  // namespace

std::vector<std::string> golden::CaseNames() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kCases)) {
    if (entry.is_directory()) names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string golden::Findings(const std::string& case_name) {
  return FindingsIn(kCases / case_name);
}

namespace {

using golden::CaseNames;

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
      if (name.rfind(lower, 0) == 0 && FindingsIn(kCases / name).find("[" + code + "]") !=
                                           std::string::npos) {
        found = true;
      }
    }
    EXPECT_TRUE(found) << "no golden case shows " << code;
  }
}

}  // namespace
}  // namespace lr
