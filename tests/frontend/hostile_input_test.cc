// Bad input never crashes, hangs or grows without bound: it becomes diagnostics.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "pipeline/config.h"
#include "pipeline/check.h"
#include "tests/frontend/test_util.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
using testing_util::ParseText;

TEST(HostileInput, RandomBytesGiveBoundedDiagnostics) {
  std::mt19937_64 rng(20261214);
  for (int round = 0; round < 200; ++round) {
    std::string bytes(1 + rng() % 4096, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
    auto p = ParseText(bytes);
    EXPECT_LE(p->diagnostics.size(), 102u);
  }
}

TEST(HostileInput, RandomTokenSoupGivesDiagnostics) {
  static const char* kPieces[] = {"skill", "{", "}", "(", ")", ";", "->", "start", ":", "x",
                                  "90 deg", "@p", ".", ",", "=", "action", "exit", "<<", ">>",
                                  "\"s\"", "/*", "*/", "//", "\n", "workcell", "box", "at"};
  std::mt19937_64 rng(7);
  for (int round = 0; round < 500; ++round) {
    std::string text = "package a;\n";
    const int count = static_cast<int>(rng() % 300);
    for (int i = 0; i < count; ++i) {
      text += kPieces[rng() % (sizeof kPieces / sizeof *kPieces)];
      text += ' ';
    }
    auto p = ParseText(text);
    // No crash, and what is wrong is said: at least one error, every finding inside the file.
    std::size_t errors = 0;
    for (const Diagnostic& d : p->diagnostics) {
      errors += d.severity == Severity::kError;
      ASSERT_TRUE(d.span.valid()) << "round " << round << ": " << d.message << "\n" << text;
      EXPECT_EQ(d.span.file, 0u) << "round " << round;
      EXPECT_LE(d.span.begin, d.span.end) << "round " << round << ": " << d.message;
      EXPECT_LE(d.span.end, text.size()) << "round " << round << ": " << d.message;
      EXPECT_FALSE(d.message.empty()) << "round " << round;
    }
    EXPECT_GE(errors, 1u) << "round " << round << " parsed without an error:\n" << text;
    EXPECT_LE(p->diagnostics.size(), 102u) << "round " << round;
  }
}

TEST(HostileInput, FiftyMegabyteFileIsHandled) {
  const fs::path dir = fs::temp_directory_path() / "lr-hostile-big";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream out(dir / "Big.skill", std::ios::binary);
    std::string chunk;
    for (int i = 0; i < 1000; ++i) chunk += "x -> y (a = 1 + 2); ";
    for (std::size_t written = 0; written < (50u << 20); written += chunk.size()) out << chunk;
  }
  auto run = RunCheck(CheckOptionsFor({dir.string()}, {}, {}));
  EXPECT_LE(run->diagnostics.size(), 110u);
  EXPECT_GE(run->error_count(), 1u);
  fs::remove_all(dir);
}

TEST(HostileInput, EmptyAndWhitespaceFiles) {
  for (const char* text : {"", " ", "\n\n\n", "// only a comment\n", "\xEF\xBB\xBF"}) {
    auto p = ParseText(text);
    ASSERT_EQ(p->diagnostics.size(), 1u) << text;
    EXPECT_EQ(p->diagnostics[0].code, Code::LR003);
  }
}

TEST(HostileInput, InvalidUtf8InCommentsAndStrings) {
  auto p = ParseText("package a; // \xff\xfe\nworkcell C { robot r urdf \"\xc3\x28\" base (0 m, 0 m, 0 m); }\n");
  std::vector<Code> codes;
  for (const Diagnostic& d : p->diagnostics) codes.push_back(d.code);
  EXPECT_EQ(codes, (std::vector<Code>{Code::LR001, Code::LR001}));
}

// lightrocks.toml from memory (found by tests/fuzz/fuzz_config.cc): a gate must be a number it
// can compare with, and a refusal says why on one line whatever the text quoted in it holds.
TEST(HostileInput, ConfigRefusesGatesThatAreNotFinite) {
  std::string error;
  EXPECT_FALSE(ParseConfig("/cfg/lightrocks.toml", "[thresholds]\nmin_success_probability = nan\n",
                           error));
  EXPECT_NE(error.find("`min_success_probability` must be a number in [0, 1]"), std::string::npos)
      << error;
  for (const char* time : {"nan s", "inf s", "-inf s", "infinity ms", "1e999 s"}) {
    error.clear();
    const std::string text =
        "[thresholds.ScrewAssembly]\nmax_expected_cycle_time = \"" + std::string(time) + "\"\n";
    EXPECT_FALSE(ParseConfig("/cfg/lightrocks.toml", text, error)) << time;
    EXPECT_NE(error.find("must be a duration such as"), std::string::npos) << error;
  }
  const auto fine = ParseConfig("/cfg/lightrocks.toml",
                                "[thresholds]\nmax_expected_cycle_time = \"0x1p3 s\"\n", error);
  ASSERT_TRUE(fine) << error;
  EXPECT_EQ(fine->thresholds.max_expected_cycle_seconds, 8.0);
}

TEST(HostileInput, ConfigErrorsStayOnOneLine) {
  for (const char* text : {"roots = [t\n]\n", "[severity]\n\"LR\\n409\" = \"off\"\n",
                           "[thresholds]\nmax_expected_cycle_time = \"1\\r\\n s\"\n",
                           "a = \"\x01\"\nb = \x02\n"}) {
    std::string error;
    EXPECT_FALSE(ParseConfig("/cfg/lightrocks.toml", text, error)) << text;
    EXPECT_FALSE(error.empty()) << text;
    EXPECT_EQ(error.find_first_of("\n\r\x01\x02"), std::string::npos) << error;
  }
  std::string error;
  EXPECT_FALSE(ParseConfig("/cfg/lightrocks.toml", "roots = [t\n]\n", error));
  EXPECT_NE(error.find("saw 't\\n'"), std::string::npos) << error;
}

TEST(HostileInput, ConfigFromMemoryResolvesPathsAgainstItsFile) {
  std::string error;
  const auto config = ParseConfig("/cfg/sub/lightrocks.toml",
                                  "roots = [\"models\", \"../lib\"]\n[severity]\nlr409 = \"off\"\n",
                                  error);
  ASSERT_TRUE(config) << error;
  EXPECT_EQ(config->path, "/cfg/sub/lightrocks.toml");
  EXPECT_EQ(config->roots, (std::vector<std::string>{"/cfg/sub/models", "/cfg/lib"}));
  ASSERT_EQ(config->severity.size(), 1u);
  EXPECT_FALSE(config->severity.begin()->second.has_value());
}

}  // namespace
}  // namespace lr
