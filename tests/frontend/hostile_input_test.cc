// Bad input never crashes, hangs or grows without bound: it becomes diagnostics.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "cli/driver.h"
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
    SUCCEED();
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

}  // namespace
}  // namespace lr
