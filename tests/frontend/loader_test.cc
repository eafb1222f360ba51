#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli/driver.h"
#include "frontend/loader.h"
#include "frontend/symbol_table.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("lr-loader-" + name)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }
  void Write(const std::string& relative, const std::string& text) const {
    fs::create_directories((path_ / relative).parent_path());
    std::ofstream(path_ / relative, std::ios::binary) << text;
  }

 private:
  fs::path path_;
};

std::vector<std::string> Codes(const CheckRun& run) {
  std::vector<std::string> codes;
  for (const Diagnostic& d : run.diagnostics) codes.emplace_back(Info(d.code).name);
  return codes;
}

const char* kOpen = "package demo;\naction Open {\n  execution { g.open(); }\n  exit done: true;\n}\n";

TEST(Loader, PackageMustMatchFolder) {
  TempDir dir("package");
  dir.Write("demo/Open.action", std::string(kOpen).replace(8, 4, "wrong"));
  auto run = RunCheck(CheckOptionsFor({dir.path().string()}, {}, {}));
  ASSERT_FALSE(run->diagnostics.empty());
  EXPECT_EQ(run->diagnostics[0].code, Code::LR006);
  ASSERT_TRUE(run->diagnostics[0].help.has_value());
  EXPECT_NE(run->diagnostics[0].help->find("package demo;"), std::string::npos);
}

TEST(Loader, ModelNameMustMatchFileName) {
  TempDir dir("name");
  dir.Write("demo/Close.action", kOpen);
  LoadOptions options;
  options.paths = {dir.path().string()};
  DiagnosticSink sink;
  ModelSet set = LoadModels(options, sink);
  ASSERT_EQ(sink.diagnostics().size(), 1u);
  EXPECT_EQ(sink.diagnostics()[0].code, Code::LR005);
}

TEST(Loader, LoneFileInfersItsRootFromThePackage) {
  TempDir dir("lone");
  dir.Write("demo/Open.action", kOpen);
  LoadOptions options;
  options.paths = {(dir.path() / "demo/Open.action").string()};
  DiagnosticSink sink;
  ModelSet set = LoadModels(options, sink);
  ASSERT_EQ(set.files.size(), 1u);
  EXPECT_TRUE(sink.diagnostics().empty());
  EXPECT_EQ(set.files[0].folder_package, "demo");
}

TEST(Loader, MissingPathIsAFatalIoProblem) {
  LoadOptions options;
  options.paths = {"/nonexistent/lightrocks/models"};
  DiagnosticSink sink;
  ModelSet set = LoadModels(options, sink);
  ASSERT_EQ(set.io_problems.size(), 1u);
  EXPECT_TRUE(set.io_problems[0].fatal);
}

TEST(Loader, SymlinkLoopIsReportedNotFollowed) {
  TempDir dir("symlink");
  dir.Write("demo/Open.action", kOpen);
  fs::create_directory_symlink(dir.path(), dir.path() / "demo" / "loop");
  LoadOptions options;
  options.paths = {dir.path().string()};
  DiagnosticSink sink;
  ModelSet set = LoadModels(options, sink);
  EXPECT_EQ(set.files.size(), 1u);
  ASSERT_EQ(set.io_problems.size(), 1u);
  EXPECT_FALSE(set.io_problems[0].fatal);
  EXPECT_NE(set.io_problems[0].message.find("symbolic link loop"), std::string::npos);
}

TEST(Loader, OneBrokenFileDoesNotStopTheOthers) {
  TempDir dir("broken");
  dir.Write("demo/Open.action", kOpen);
  dir.Write("demo/Broken.skill", "package demo;\nskill Broken {\n  outcomes ok\n  start -> ;\n");
  dir.Write("demo/Use.skill",
            "package demo;\nskill Use {\n  outcomes done;\n  Missing m;\n  start -> m;\n  m -> done;\n}\n");
  auto run = RunCheck(CheckOptionsFor({dir.path().string()}, {}, {}));
  const auto codes = Codes(*run);
  EXPECT_NE(std::find(codes.begin(), codes.end(), "LR003"), codes.end());
  EXPECT_NE(std::find(codes.begin(), codes.end(), "LR101"), codes.end());
}

TEST(Loader, DuplicateQualifiedNamesAcrossRootsAreLR102) {
  TempDir dir("duplicate");
  dir.Write("one/demo/Open.action", kOpen);
  dir.Write("two/demo/Open.action", kOpen);
  auto run = RunCheck(CheckOptionsFor({(dir.path() / "one").string(), (dir.path() / "two").string()}, {}, {}));
  const auto codes = Codes(*run);
  EXPECT_EQ(std::count(codes.begin(), codes.end(), "LR102"), 1);
}

TEST(Loader, ManyFilesInOneFolder) {
  TempDir dir("many");
  for (int i = 0; i < 2000; ++i) {
    const std::string name = "Open" + std::to_string(i);
    std::string text = kOpen;
    text.replace(text.find("Open"), 4, name);
    dir.Write("demo/" + name + ".action", text);
  }
  dir.Write("demo/notes.txt", "not a model");
  auto run = RunCheck(CheckOptionsFor({dir.path().string()}, {}, {}));
  EXPECT_EQ(run->requested_files, 2000u);
}

TEST(Loader, SymbolTableIndexesModelsPackagesAndInterfaces) {
  TempDir dir("symbols");
  dir.Write("demo/Open.action", kOpen);
  dir.Write("r/R.cd", "package r;\n<<robot>> classdiagram R {\n  interface G { void open(); }\n}\n");
  LoadOptions options;
  options.paths = {dir.path().string()};
  DiagnosticSink sink;
  ModelSet set = LoadModels(options, sink);
  SymbolTable table = SymbolTable::Build(set, sink);
  ASSERT_NE(table.FindModel("demo.Open"), nullptr);
  EXPECT_EQ(table.FindModel("demo.Open")->kind, ast::ModelKind::kAction);
  EXPECT_TRUE(table.PackageExists("r"));
  ASSERT_NE(table.FindInterface("r.R.G"), nullptr);
  EXPECT_TRUE(table.FindInterface("r.R.G")->robot_api);
}

}  // namespace
}  // namespace lr
