// End-to-end tests of the `lightrocks` binary: exit codes, output, and that nothing a user
// wrote changes unless asked.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string out;
};

// Runs the binary with `args` (shell words) from the source folder; stderr goes to stdout when
// `merge` is set.
Result Lightrocks(const std::string& args, bool merge = false) {
  const std::string command = "cd '" LR_SOURCE_DIR "' && '" LR_BINARY "' " + args +
                              (merge ? " 2>&1" : " 2>/dev/null");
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

TEST(Cli, VersionAndHelp) {
  Result version = Lightrocks("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("lightrocks 0.", 0), 0u) << version.out;
  Result help = Lightrocks("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("check"), std::string::npos);
  EXPECT_NE(help.out.find("explain"), std::string::npos);
}

TEST(Cli, ShippedModelsCheckClean) {
  Result r = Lightrocks("check models");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(": 0 errors, 0 warnings"), std::string::npos) << r.out;
}

TEST(Cli, MissingPathIsExitCode2WithOneLine) {
  Result r = Lightrocks("check does/not/exist", true);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find("does/not/exist"), std::string::npos);
}

TEST(Cli, UsageErrorsAreExitCode2) {
  EXPECT_EQ(Lightrocks("frobnicate").status, 2);
  EXPECT_EQ(Lightrocks("check --format yaml models").status, 2);
  EXPECT_EQ(Lightrocks("explain LR999").status, 2);
  EXPECT_EQ(Lightrocks("").status, 2);
}

TEST(Cli, ErrorsAreExitCode1AndRendered) {
  Result r = Lightrocks("check tests/golden/cases/lr104_transition -I tests/golden/cases/lr104_transition "
                 "-I tests/golden/lib");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("error[LR104]: `grip` (action `Grip`) has no outcome `slipped`"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("   14 |   grip:slipped -> missed;\n      |        ^~~~~~~"), std::string::npos)
      << r.out;
}

TEST(Cli, WarningsAloneAreExitCode0) {
  Result r = Lightrocks("check tests/golden/cases/lr108_unused_import -I "
                 "tests/golden/cases/lr108_unused_import -I tests/golden/lib");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("warning[LR108]"), std::string::npos);
}

TEST(Cli, JsonOutputIsValidAndComplete) {
  Result r = Lightrocks("check --format json tests/golden/cases/lr102_duplicate -I "
                 "tests/golden/cases/lr102_duplicate -I tests/golden/lib");
  EXPECT_EQ(r.status, 1);
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["tool"]["name"], "lightrocks");
  ASSERT_FALSE(json["findings"].empty());
  const auto& first = json["findings"][0];
  EXPECT_EQ(first["code"], "LR102");
  EXPECT_EQ(first["severity"], "error");
  EXPECT_TRUE(first["location"]["start"]["line"].is_number());
  EXPECT_EQ(json["summary"]["errors"], json["findings"].size());
}

TEST(Cli, OutputIsByteForByteDeterministic) {
  const std::string args = "check --format json tests/golden/cases -I tests/golden/lib";
  EXPECT_EQ(Lightrocks(args).out, Lightrocks(args).out);
}

TEST(Cli, FmtCheckPassesOnShippedModels) {
  Result r = Lightrocks("fmt --check models");
  EXPECT_EQ(r.status, 0) << r.out;
}

TEST(Cli, FmtChangesFilesOnlyWithWrite) {
  const fs::path dir = fs::temp_directory_path() / "lr-cli-fmt";
  fs::remove_all(dir);
  fs::create_directories(dir / "demo");
  const std::string messy = "package demo;\nskill S{outcomes ok;A a;start->a;a->ok;}\n";
  std::ofstream(dir / "demo/S.skill") << messy;
  Result printed = Lightrocks("fmt '" + dir.string() + "'");
  EXPECT_EQ(printed.status, 0);
  EXPECT_NE(printed.out.find("  start -> a;\n"), std::string::npos) << printed.out;
  EXPECT_EQ(Read(dir / "demo/S.skill"), messy);
  Result check = Lightrocks("fmt --check '" + dir.string() + "'");
  EXPECT_EQ(check.status, 1);
  EXPECT_EQ(Read(dir / "demo/S.skill"), messy);
  Result write = Lightrocks("fmt --write '" + dir.string() + "'");
  EXPECT_EQ(write.status, 0);
  EXPECT_EQ(Read(dir / "demo/S.skill"), printed.out);
  EXPECT_EQ(Lightrocks("fmt --check '" + dir.string() + "'").status, 0);
  fs::remove_all(dir);
}

TEST(Cli, FmtRefusesFilesWithSyntaxErrors) {
  const fs::path dir = fs::temp_directory_path() / "lr-cli-fmt-broken";
  fs::remove_all(dir);
  fs::create_directories(dir / "demo");
  const std::string broken = "package demo;\nskill S { outcomes ok; start -> ; }\n";
  std::ofstream(dir / "demo/S.skill") << broken;
  Result r = Lightrocks("fmt --write '" + dir.string() + "'", true);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("LR003"), std::string::npos);
  EXPECT_EQ(Read(dir / "demo/S.skill"), broken);
  fs::remove_all(dir);
}

TEST(Cli, ExplainPrintsTheLongExplanation) {
  Result r = Lightrocks("explain lr404");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.rfind("# LR404:", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("## Erroneous example"), std::string::npos);
}

}  // namespace
