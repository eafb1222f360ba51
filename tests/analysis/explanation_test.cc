// Every diagnostic code has a long explanation, and its erroneous example produces exactly that
// code (rustc's `compile_fail,E0382`), while its fixed example has no errors. The user
// documentation stands on its own and its language reference covers every model language.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include "cli/commands.h"
#include "pipeline/analyze.h"
#include "pipeline/check.h"
#include "cli/explanations.h"
#include "sim/simulation.h"
#include "tests/analysis/golden.h"
#include "verification/verify.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

// Examples that need a phase this build does not run from `check` and `verify`: the
// probabilistic gates (LR502, LR503) and the simulation, which starts at `home` and so checks
// the motion to a skill's first target (the LR603–LR605 examples, LR611).
// Codes whose example cannot be free of other errors (LR618 follows an LR601 or LR602) or needs
// a run too large for an example (LR615): their examples are checked for well-formedness here,
// and the codes by the simulation tests.
const std::set<std::string> kNotFromCheck = {"LR614", "LR615", "LR618"};

struct ExampleFile {
  std::string path;
  std::string text;
  bool workcell = false;
};

std::string Section(std::string_view markdown, std::string_view heading) {
  const auto begin = markdown.find(heading);
  if (begin == std::string_view::npos) return {};
  const auto body = begin + heading.size();
  const auto end = markdown.find("\n## ", body);
  return std::string(markdown.substr(body, end == std::string_view::npos ? end : end - body));
}

std::vector<ExampleFile> Blocks(const std::string& section) {
  std::vector<ExampleFile> files;
  static const std::regex kFence(R"(```(\w+) file=(\S+)( workcell)?\n([\s\S]*?)```)");
  for (std::sregex_iterator it(section.begin(), section.end(), kFence), end; it != end; ++it) {
    files.push_back({(*it)[2].str(), (*it)[4].str(), (*it)[3].matched});
  }
  return files;
}

std::vector<Diagnostic> RunExample(const std::vector<ExampleFile>& files, const fs::path& dir) {
  std::string workcell, config, stats_file;
  for (const ExampleFile& file : files) {
    fs::create_directories((dir / file.path).parent_path());
    std::ofstream(dir / file.path, std::ios::binary) << file.text;
    if (file.workcell) workcell = (dir / file.path).string();
    if (file.path == "lightrocks.toml") config = (dir / file.path).string();
    if (file.path.ends_with(".csv")) stats_file = (dir / file.path).string();
  }
  auto run = RunCheck(CheckOptionsFor({dir.string()}, {dir.string()}, workcell));
  std::vector<Diagnostic> diagnostics = run->diagnostics;
  // With thresholds or outcome statistics the example is also analysed, as `lightrocks analyze`.
  if (!config.empty() || !stats_file.empty()) {
    AnalyzeOptions analyze;
    analyze.check = CheckOptionsFor({dir.string()}, {dir.string()}, workcell);
    analyze.outcome_stats = stats_file;
    if (!config.empty()) {
      std::string error;
      const std::optional<Config> loaded = LoadConfig(config, error);
      EXPECT_TRUE(loaded.has_value()) << error;
      if (loaded) {
        analyze.goals.thresholds = loaded->thresholds;
        analyze.goals.process_thresholds = loaded->process_thresholds;
      }
    }
    const AnalyzeResult analyzed = RunAnalysis(analyze);
    EXPECT_TRUE(analyzed.ok()) << analyzed.problem_message;
    diagnostics = analyzed.run->diagnostics;
  }
  // With a workcell the example is also verified, as `lightrocks verify` does.
  if (!workcell.empty()) {
    for (std::size_t i = 0; i < run->models.files.size(); ++i) {
      const ModelSymbol* model = run->symbols->ModelOfFile(i);
      if (model == nullptr || model->kind != ast::ModelKind::kWorkcell) continue;
      std::vector<bool> requested(run->models.sources.size(), false);
      for (const LoadedFile& file : run->models.files) requested[file.id] = file.requested;
      DiagnosticSink sink;
      // As `lightrocks verify` does: poses and bindings, then every path simulated.
      auto cell = BuildKinematicCell(*run->program, *model, run->models.sources, sink, VerifyOptions{});
      Verify(*run->program, *cell, requested, sink);
      if (cell->usable()) {
        for (const ModelSymbol* root : SimulationRoots(*run->program, requested)) {
          Simulate(*run->program, *root, *cell, sink, SimOptions{});
        }
      }
      for (const Diagnostic& d : sink.diagnostics()) diagnostics.push_back(d);
    }
  }
  return diagnostics;
}

class ExplanationTest : public testing::TestWithParam<std::string> {};

TEST_P(ExplanationTest, HasExplanationWithExamples) {
  const std::string code = GetParam();
  const Explanation* found = nullptr;
  for (const Explanation& e : AllExplanations()) {
    if (e.code == code) found = &e;
  }
  ASSERT_NE(found, nullptr) << code << " has no docs/explanations/" << code << ".md";
  EXPECT_EQ(found->markdown.rfind("# " + code + ":", 0), 0u);
  const std::string markdown(found->markdown);
  EXPECT_FALSE(Blocks(Section(markdown, "## Erroneous example")).empty()) << code;
}

std::string MarkdownOf(const std::string& code) {
  for (const Explanation& e : AllExplanations()) {
    if (e.code == code) return std::string(e.markdown);
  }
  return {};
}

class CheckedExampleTest : public testing::TestWithParam<std::string> {};
class LaterPhaseExampleTest : public testing::TestWithParam<std::string> {};

// Codes of later phases: their examples are at least well-formed models (no syntax, name or
// layout errors), so they stay runnable when those phases arrive.
TEST_P(LaterPhaseExampleTest, ExampleIsWellFormed) {
  const std::string code = GetParam();
  const std::string markdown = MarkdownOf(code);
  ASSERT_FALSE(markdown.empty());
  const fs::path dir = fs::temp_directory_path() / ("lr-explain-later-" + code);
  fs::remove_all(dir);
  const auto files = Blocks(Section(markdown, "## Erroneous example"));
  ASSERT_FALSE(files.empty());
  for (const Diagnostic& d : RunExample(files, dir)) {
    EXPECT_GT(d.code, Code::LR006) << code << " example: " << Info(d.code).name << " " << d.message;
  }
  fs::remove_all(dir);
}

TEST_P(CheckedExampleTest, ErroneousExampleProducesItsCode) {
  const std::string code = GetParam();
  std::string markdown;
  for (const Explanation& e : AllExplanations()) {
    if (e.code == code) markdown = std::string(e.markdown);
  }
  ASSERT_FALSE(markdown.empty());
  const fs::path dir = fs::temp_directory_path() / ("lr-explain-" + code);
  fs::remove_all(dir);
  const auto erroneous = Blocks(Section(markdown, "## Erroneous example"));
  const auto diagnostics = RunExample(erroneous, dir);
  bool has_code = false;
  for (const Diagnostic& d : diagnostics) {
    const std::string name(Info(d.code).name);
    if (name == code) has_code = true;
    if (name != code) {
      EXPECT_NE(d.severity, Severity::kError) << code << " example also gives " << name << ": "
                                              << d.message;
    }
  }
  EXPECT_TRUE(has_code) << "the erroneous example of " << code << " does not produce it";

  // The fixed example replaces the files it names and has no errors.
  const auto fixed = Blocks(Section(markdown, "## Fixed example"));
  if (!fixed.empty()) {
    // The fixed example is the near miss: it must not produce the code, nor any error.
    for (const auto& d : RunExample(fixed, dir)) {
      EXPECT_NE(d.severity, Severity::kError)
          << "fixed example of " << code << " gives " << Info(d.code).name << ": " << d.message;
      EXPECT_NE(std::string(Info(d.code).name), code)
          << "the fixed example of " << code << " still produces it: " << d.message;
    }
  }
  fs::remove_all(dir);
}

std::vector<std::string> AllCodeNames() {
  std::vector<std::string> names;
  for (const CodeInfo& info : AllCodes()) names.emplace_back(info.name);
  return names;
}

std::vector<std::string> CodeNames(bool from_check) {
  std::vector<std::string> names;
  for (const std::string& name : AllCodeNames()) {
    if (kNotFromCheck.contains(name) != from_check) names.push_back(name);
  }
  return names;
}

auto ParamName = [](const testing::TestParamInfo<std::string>& info) { return info.param; };
INSTANTIATE_TEST_SUITE_P(Codes, ExplanationTest, testing::ValuesIn(AllCodeNames()), ParamName);
INSTANTIATE_TEST_SUITE_P(Codes, CheckedExampleTest, testing::ValuesIn(CodeNames(true)), ParamName);
INSTANTIATE_TEST_SUITE_P(Codes, LaterPhaseExampleTest, testing::ValuesIn(CodeNames(false)),
                         ParamName);

TEST(Explanations, NoExplanationForAnUnknownCode) {
  const std::vector<std::string> names = AllCodeNames();
  const std::set<std::string> codes(names.begin(), names.end());
  for (const Explanation& e : AllExplanations()) {
    EXPECT_TRUE(codes.contains(std::string(e.code))) << e.code;
  }
}

TEST(Explanations, DiagnosticsReferenceIsUpToDate) {
  std::ostringstream out, err;
  ASSERT_EQ(RunExplainCommand("", true, out, err), 0);
  std::ifstream in(fs::path(LR_SOURCE_DIR) / "docs/diagnostics.md", std::ios::binary);
  std::stringstream committed;
  committed << in.rdbuf();
  EXPECT_EQ(committed.str(), out.str())
      << "regenerate with `build/cli/lightrocks explain --all > docs/diagnostics.md`";
}

// Users have docs/ and `lightrocks explain`, not the project's internal specification: nothing
// they read may send them there.
const std::vector<std::string> kInternalDocuments = {"LANGUAGE.md", "VERIFICATION.md",
                                                     "ARCHITECTURE.md", "STYLE.md", "shared/spec"};

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Every text users read: the files under docs/ and the explanations built into the binary.
std::vector<std::pair<std::string, std::string>> UserDocuments() {
  std::vector<std::pair<std::string, std::string>> documents;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(LR_SOURCE_DIR) / "docs")) {
    if (entry.is_regular_file()) {
      documents.emplace_back(entry.path().string(), ReadText(entry.path()));
    }
  }
  for (const Explanation& e : AllExplanations()) {
    documents.emplace_back("the embedded explanation of " + std::string(e.code),
                           std::string(e.markdown));
  }
  return documents;
}

TEST(Documentation, CitesNoInternalSpecification) {
  const auto documents = UserDocuments();
  ASSERT_GT(documents.size(), 2 * AllExplanations().size());
  for (const auto& [name, text] : documents) {
    for (const std::string& internal : kInternalDocuments) {
      EXPECT_EQ(text.find(internal), std::string::npos) << name << " mentions " << internal;
    }
  }
}

// The headings of a markdown text, without the `#`s, outside fenced code blocks.
std::vector<std::pair<int, std::string>> Headings(const std::string& markdown) {
  std::vector<std::pair<int, std::string>> headings;
  std::istringstream lines(markdown);
  bool in_code = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with("```")) in_code = !in_code;
    if (in_code || !line.starts_with("#")) continue;
    const std::size_t level = line.find_first_not_of('#');
    if (level == std::string::npos || line[level] != ' ') continue;
    headings.emplace_back(static_cast<int>(level), line.substr(level + 1));
  }
  return headings;
}

TEST(Documentation, LanguageReferenceHasASectionPerLanguage) {
  const fs::path path = fs::path(LR_SOURCE_DIR) / "docs/language.md";
  ASSERT_TRUE(fs::is_regular_file(path)) << path;
  const std::string markdown = ReadText(path);
  const auto headings = Headings(markdown);
  for (const std::string extension :
       {".cd", ".action", ".skill", ".task", ".process", ".workcell"}) {
    const std::string tag = "(`" + extension + "`)";
    const auto heading = std::find_if(headings.begin(), headings.end(),
                                      [&](const auto& h) { return h.second.ends_with(tag); });
    ASSERT_NE(heading, headings.end()) << "docs/language.md has no section for " << extension;
    // The section has a grammar or an example: a fenced block before the next heading.
    const std::size_t begin = markdown.find("# " + heading->second + "\n");
    ASSERT_NE(begin, std::string::npos);
    const std::size_t next = markdown.find("\n#", begin + 1);
    const std::size_t fence = markdown.find("\n```", begin);
    EXPECT_LT(fence, next) << "the section for " << extension << " has no grammar or example";
  }
  const auto scenario = std::find_if(headings.begin(), headings.end(),
                                     [](const auto& h) { return h.second == "Scenario files"; });
  EXPECT_NE(scenario, headings.end()) << "docs/language.md has no section for scenario files";
}

// "docs/language.md, Workcells" in the documentation names a section that exists.
TEST(Documentation, LanguageReferenceCitationsNameItsSections) {
  std::vector<std::string> titles;
  const std::string language = ReadText(fs::path(LR_SOURCE_DIR) / "docs/language.md");
  for (const auto& [level, title] : Headings(language)) {
    titles.push_back(title.substr(0, title.find(" (`")));  // `Workcells (`.workcell`)`
  }
  const std::string cite = "docs/language.md, ";
  std::size_t citations = 0;
  for (const auto& [name, text] : UserDocuments()) {
    for (std::size_t at = text.find(cite); at != std::string::npos; at = text.find(cite, at + 1)) {
      ++citations;
      const std::string_view rest = std::string_view(text).substr(at + cite.size());
      const bool known = std::any_of(titles.begin(), titles.end(),
                                     [&](const std::string& t) { return rest.starts_with(t); });
      EXPECT_TRUE(known) << name << " cites a section docs/language.md does not have: "
                         << rest.substr(0, 40);
    }
  }
  EXPECT_GT(citations, 0u);
}

}  // namespace
}  // namespace lr

// Carbon's coverage test over every code of the registry, LR001 to LR618: each is produced by a
// golden case (tests/golden/cases, checked in full by golden_test.cc) or by the erroneous
// example of its explanation. A code that nothing produces fails here.

namespace lr {
namespace {

TEST(Coverage, EveryCodeIsProducedByAGoldenCaseOrItsExplanation) {
  std::string golden;
  for (const std::string& name : golden::CaseNames()) golden += golden::Findings(name);
  std::size_t by_golden = 0, by_example = 0;
  for (const CodeInfo& info : AllCodes()) {
    const std::string code(info.name);
    if (golden.find("[" + code + "]: ") != std::string::npos) {
      ++by_golden;
      continue;
    }
    const fs::path dir = fs::temp_directory_path() / ("lr-coverage-" + code);
    fs::remove_all(dir);
    const auto files = Blocks(Section(MarkdownOf(code), "## Erroneous example"));
    bool produced = false;
    if (!files.empty()) {
      for (const Diagnostic& d : RunExample(files, dir)) produced = produced || d.code == info.code;
    }
    fs::remove_all(dir);
    by_example += produced;
    EXPECT_TRUE(produced) << code << " is produced by no golden case and not by the erroneous "
                          << "example of docs/explanations/" << code << ".md";
  }
  std::printf("%zu codes shown by golden cases, %zu by their explanations only\n", by_golden,
              by_example);
}

}  // namespace
}  // namespace lr
