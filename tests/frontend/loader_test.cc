#include "frontend/loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "frontend/symbol_table.h"
#include "pipeline/check.h"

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

// An edit that keeps a file's declarations updates the table in place of building it again: the
// same answers as Build, pointing into the new trees; any change of what is declared is Build's.
TEST(Loader, SymbolTableUpdateAfterAnEditAgreesWithBuild) {
  TempDir dir("symbols-update");
  dir.Write("demo/Open.action", kOpen);
  const std::string diagram = "package r;\n<<robot>> classdiagram R {\n  interface G { void open(); }\n  interface H { }\n}\n";
  dir.Write("r/R.cd", diagram);
  LoadOptions options;
  options.paths = {dir.path().string()};
  DiagnosticSink sink;
  const ModelSet before = LoadModels(options, sink);
  const SymbolTable previous = SymbolTable::Build(before, sink);
  ASSERT_EQ(sink.ErrorCount(), 0u);
  std::size_t cd = 0;
  for (std::size_t i = 0; i < before.files.size(); ++i) {
    if (before.files[i].display_path.ends_with("R.cd")) cd = i;
  }
  const auto reload = [&](const std::string& text) {
    DiagnosticSink reload_sink;
    std::optional<ModelSet> after = ReloadFiles(before, {{cd, text}}, 1 << 20, nullptr, reload_sink);
    EXPECT_TRUE(after.has_value());
    return std::move(*after);
  };
  // A method added and a comment: same declarations.
  const ModelSet edited = reload("// edited\n" + diagram.substr(0, diagram.find("void open();")) +
                                 "void open(); void close();" +
                                 diagram.substr(diagram.find("void open();") + 12));
  DiagnosticSink update_sink;
  const std::optional<SymbolTable> updated = SymbolTable::Update(previous, edited, {cd}, update_sink);
  ASSERT_TRUE(updated.has_value());
  DiagnosticSink build_sink;
  const SymbolTable built = SymbolTable::Build(edited, build_sink);
  EXPECT_TRUE(updated->SameDeclarations(built));
  for (const char* name : {"r.R.G", "r.R.H"}) {
    ASSERT_NE(updated->FindInterface(name), nullptr) << name;
    EXPECT_EQ(updated->FindInterface(name)->decl, built.FindInterface(name)->decl) << name;
    EXPECT_EQ(updated->FindInterface(name)->diagram, updated->FindModel("r.R"));
  }
  EXPECT_EQ(updated->FindInterface("r.R.G")->decl->methods.size(), 2u);
  EXPECT_EQ(updated->FindModel("r.R")->file, edited.files[cd].ast.get());
  EXPECT_EQ(updated->ModelOfFile(cd), updated->FindModel("r.R"));
  EXPECT_EQ(updated->FindModel("demo.Open")->file, before.files[1 - cd].ast.get());
  EXPECT_EQ(update_sink.diagnostics().size(), 0u);
  // What a file declares changed: an interface renamed, added, removed, or made no robot API.
  for (const std::string& text :
       {std::string("package r;\n<<robot>> classdiagram R {\n  interface G2 { }\n  interface H { }\n}\n"),
        std::string("package r;\n<<robot>> classdiagram R {\n  interface G { }\n  interface H { }\n  interface I { }\n}\n"),
        std::string("package r;\n<<robot>> classdiagram R {\n  interface G { }\n}\n"),
        std::string("package r;\nclassdiagram R {\n  interface G { }\n  interface H { }\n}\n")}) {
    const ModelSet changed = reload(text);
    DiagnosticSink changed_sink;
    EXPECT_FALSE(SymbolTable::Update(previous, changed, {cd}, changed_sink).has_value()) << text;
  }
}

// --- in-memory sources (SourceOverlays) ---

TEST(SourceOverlays, PathsAreComparedAbsoluteAndNormal) {
  SourceOverlays overlays;
  overlays.Set("/lib/demo/./x/../Open.action", "a");
  ASSERT_NE(overlays.Find("/lib/demo/Open.action"), nullptr);
  EXPECT_EQ(*overlays.Find("//lib//demo/Open.action"), "a");
  EXPECT_EQ(overlays.Find("/lib/demo/open.action"), nullptr);
  overlays.Set("relative/R.cd", "b");
  ASSERT_NE(overlays.Find((fs::current_path() / "relative/R.cd").string()), nullptr);
  overlays.Set("/lib/demo/Open.action", "replaced");
  EXPECT_EQ(overlays.size(), 2u);
  EXPECT_EQ(*overlays.Find("/lib/demo/Open.action"), "replaced");
  EXPECT_TRUE(overlays.Erase("/lib/demo/Open.action"));
  EXPECT_FALSE(overlays.Erase("/lib/demo/Open.action"));
  EXPECT_EQ(overlays.Find("/lib/demo/Open.action"), nullptr);
}

TEST(SourceOverlays, FoldersExistWhereOverlaysLie) {
  SourceOverlays overlays;
  overlays.Set("/lib/a/b/Deep.skill", "");
  overlays.Set("/lib/a.skill", "");
  overlays.Set("/lib/a/Top.task", "");
  overlays.Set("/lib/z/Z.cd", "");
  EXPECT_TRUE(overlays.HoldsFolder("/lib"));
  EXPECT_TRUE(overlays.HoldsFolder("/lib/a/"));
  EXPECT_TRUE(overlays.HoldsFolder("/"));
  EXPECT_FALSE(overlays.HoldsFolder("/lib/a/b/Deep.skill"));
  EXPECT_FALSE(overlays.HoldsFolder("/li"));
  std::vector<std::string> listed;
  for (const SourceOverlays::Entry& e : overlays.List("/lib")) {
    listed.push_back(e.name + (e.is_folder ? "/" : ""));
  }
  // `a.skill` sorts between `a` and `a/b`: the folder `a` is still listed once.
  EXPECT_EQ(listed, (std::vector<std::string>{"a/", "a.skill", "z/"}));
  ASSERT_EQ(overlays.List("/lib/a").size(), 2u);
  EXPECT_TRUE(overlays.List("/elsewhere").empty());
}

TEST(SourceOverlays, AFolderIsNoOverlayPath) {
  SourceOverlays overlays;
  EXPECT_THROW(overlays.Set("/lib/demo/", "x"), std::invalid_argument);
  EXPECT_THROW(overlays.Set("/lib/..", "x"), std::invalid_argument);
  EXPECT_THROW(overlays.Set("", "x"), std::invalid_argument);
  EXPECT_TRUE(overlays.empty());
}

TEST(Loader, OverlayStandsInForItsFile) {
  TempDir dir("overlay-over-file");
  dir.Write("demo/Open.action", kOpen);
  SourceOverlays overlays;
  // The unsaved buffer renamed the model: the file on disk does not count.
  std::string renamed = kOpen;
  renamed.replace(renamed.find("Open"), 4, "Shut");
  overlays.Set((dir.path() / "demo/Open.action").string(), renamed);
  LoadOptions options;
  options.paths = {dir.path().string()};
  options.overlays = &overlays;
  DiagnosticSink sink;
  ModelSet set = LoadModels(options, sink);
  ASSERT_EQ(set.files.size(), 1u);
  EXPECT_EQ(set.sources.file(set.files[0].id).text(), renamed);
  EXPECT_EQ(set.files[0].display_path, (dir.path() / "demo/Open.action").generic_string());
  ASSERT_EQ(sink.diagnostics().size(), 1u);
  EXPECT_EQ(sink.diagnostics()[0].code, Code::LR005);
}

TEST(Loader, OverlayWithoutFileIsFoundBesideTheFiles) {
  TempDir dir("overlay-new-file");
  dir.Write("demo/Open.action", kOpen);
  dir.Write("demo/Use.skill",
            "package demo;\nskill Use {\n  outcomes done;\n  Close c;\n  start -> c;\n  c -> done;\n}\n");
  std::string close = kOpen;
  close.replace(close.find("Open"), 4, "Close");
  SourceOverlays overlays;
  overlays.Set((dir.path() / "demo/Close.action").string(), close);
  // In a folder that does not exist on disk either.
  overlays.Set((dir.path() / "extra/New.cd").string(),
               "package extra;\nclassdiagram New {\n  interface I { void f(); }\n}\n");
  CheckOptions options = CheckOptionsFor({dir.path().string()});
  auto unknown = [](const CheckRun& run) {  // LR101: `Close` names no model
    const auto codes = Codes(run);
    return std::count(codes.begin(), codes.end(), "LR101");
  };
  EXPECT_EQ(unknown(*RunCheck(options)), 1);
  options.overlays = &overlays;
  auto run = RunCheck(options);
  EXPECT_EQ(unknown(*run), 0);
  std::vector<std::string> paths;
  for (const LoadedFile& file : run->models.files) {
    paths.push_back(fs::path(file.display_path).lexically_relative(dir.path()).generic_string());
  }
  EXPECT_EQ(paths, (std::vector<std::string>{"demo/Close.action", "demo/Open.action",
                                             "demo/Use.skill", "extra/New.cd"}));
  EXPECT_EQ(run->requested_files, 4u);
  EXPECT_FALSE(run->has_fatal_io_problem());
}

TEST(Loader, LibraryInMemoryAloneLoadsWithoutTheDisk) {
  const std::string root = "/nonexistent/lightrocks-overlay-library";
  SourceOverlays overlays;
  overlays.Set(root + "/demo/Open.action", kOpen);
  overlays.Set(root + "/demo/notes.txt", "not a model");
  overlays.Set(root + "/other/Misplaced.action", std::string(kOpen).replace(21, 4, "Misplaced"));
  LoadOptions options;
  options.paths = {root};
  options.overlays = &overlays;
  options.use_disk = false;
  DiagnosticSink sink;
  ModelSet set = LoadModels(options, sink);
  EXPECT_TRUE(set.io_problems.empty());
  ASSERT_EQ(set.files.size(), 2u);
  EXPECT_EQ(set.files[0].display_path, root + "/demo/Open.action");
  EXPECT_EQ(set.files[0].folder_package, "demo");
  EXPECT_TRUE(set.files[0].requested);
  EXPECT_EQ(set.files[1].folder_package, "other");
  ASSERT_EQ(sink.diagnostics().size(), 1u);  // `package demo` in the folder `other`
  EXPECT_EQ(sink.diagnostics()[0].code, Code::LR006);
  EXPECT_EQ(set.roots, std::vector<std::string>{root});

  // A lone overlay file finds its root from its package, and extra files may be overlays too.
  options.paths = {root + "/demo/Open.action"};
  options.extra_files = {root + "/other/Misplaced.action"};
  DiagnosticSink lone_sink;
  ModelSet lone = LoadModels(options, lone_sink);
  EXPECT_TRUE(lone.io_problems.empty());
  ASSERT_EQ(lone.files.size(), 2u);
  EXPECT_EQ(lone.files[0].folder_package, "demo");
  EXPECT_TRUE(lone.files[0].requested);
  EXPECT_FALSE(lone.files[1].requested);
}

TEST(Loader, WithoutTheDiskFilesDoNotExist) {
  TempDir dir("no-disk");
  dir.Write("demo/Open.action", kOpen);
  LoadOptions options;
  options.paths = {dir.path().string()};
  options.use_disk = false;
  DiagnosticSink sink;
  ModelSet set = LoadModels(options, sink);
  EXPECT_TRUE(set.files.empty());
  ASSERT_EQ(set.io_problems.size(), 1u);
  EXPECT_TRUE(set.io_problems[0].fatal);
  EXPECT_NE(set.io_problems[0].message.find("does not exist"), std::string::npos);
}

// Files are read with one open, one fstat and reads until the end: every size loads its bytes
// exactly (empty, one byte, across read sizes, at the limit), a file over the limit is an LR001
// and not read, and a folder named like a model file is no model file.
TEST(Loader, FilesAreReadExactlyAtEverySizeAndCappedAtTheLimit) {
  TempDir dir("read-sizes");
  const std::vector<std::size_t> sizes = {0, 1, 4095, 4096, 4097, 65536, 1u << 20};
  for (std::size_t size : sizes) {
    std::string text = "package demo;\n";
    text.resize(std::max(size, text.size()), ' ');
    if (size < text.size()) text.resize(size);
    dir.Write("demo/S" + std::to_string(size) + ".action", text);
  }
  dir.Write("demo/Over.action", std::string((1u << 20) + 1, ' '));
  fs::create_directories(dir.path() / "demo/Folder.action");
  LoadOptions options;
  options.paths = {dir.path().string()};
  options.max_file_bytes = 1u << 20;
  DiagnosticSink sink;
  ModelSet set = LoadModels(options, sink);
  EXPECT_TRUE(set.io_problems.empty());
  std::size_t checked = 0;
  for (const LoadedFile& file : set.files) {
    const std::string name = fs::path(file.display_path).filename().string();
    if (name == "Over.action") {
      EXPECT_TRUE(set.sources.file(file.id).text().empty());
      continue;
    }
    std::ifstream in(file.display_path, std::ios::binary);
    const std::string expected((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
    EXPECT_EQ(set.sources.file(file.id).text(), expected) << name;
    ++checked;
  }
  EXPECT_EQ(checked, sizes.size());
  EXPECT_EQ(set.files.size(), sizes.size() + 1);  // the folder is not among them
  std::size_t over = 0;
  for (const Diagnostic& d : sink.diagnostics()) {
    if (d.code == Code::LR001 && d.message.find("Over.action` is 1 MiB; model files are limited to "
                                                "1 MiB; it was not read") != std::string::npos) {
      ++over;
    }
  }
  EXPECT_EQ(over, 1u);
}

// A symbolic link to a model file is followed, a broken one is reported and skipped: the folder
// search looks up only the entries the listing says are links.
TEST(Loader, LinksToFilesAreFollowedAndBrokenOnesReported) {
  TempDir dir("links");
  dir.Write("demo/Open.action", kOpen);
  dir.Write("elsewhere/Real.action", "package demo;\naction Linked {\n  exit done: true;\n}\n");
  fs::create_symlink(dir.path() / "elsewhere/Real.action", dir.path() / "demo/Linked.action");
  fs::create_symlink(dir.path() / "missing.action", dir.path() / "demo/Broken.action");
  LoadOptions options;
  options.paths = {(dir.path() / "demo").string()};
  DiagnosticSink sink;
  ModelSet set = LoadModels(options, sink);
  std::vector<std::string> names;
  for (const LoadedFile& file : set.files) {
    names.push_back(fs::path(file.display_path).filename().string());
  }
  EXPECT_EQ(names, (std::vector<std::string>{"Linked.action", "Open.action"}));
  ASSERT_EQ(set.io_problems.size(), 1u);
  EXPECT_FALSE(set.io_problems[0].fatal);
  EXPECT_NE(set.io_problems[0].message.find("Broken.action"), std::string::npos);
}

TEST(Loader, OverlaysAreExcludedAndCappedAsFiles) {
  const std::string root = "/nonexistent/lightrocks-overlay-limits";
  SourceOverlays overlays;
  overlays.Set(root + "/demo/Open.action", kOpen);
  overlays.Set(root + "/skipped/Gone.action", "not even a model");
  overlays.Set(root + "/demo/Big.skill", std::string(3u << 20, ' '));
  LoadOptions options;
  options.paths = {root};
  options.exclude = {root + "/skipped/**"};
  options.max_file_bytes = 2u << 20;
  options.overlays = &overlays;
  options.use_disk = false;
  DiagnosticSink sink;
  ModelSet set = LoadModels(options, sink);
  ASSERT_EQ(set.files.size(), 2u);  // Big.skill (not read) and Open.action
  ASSERT_EQ(sink.diagnostics().size(), 1u);
  EXPECT_EQ(sink.diagnostics()[0].code, Code::LR001);
  EXPECT_NE(sink.diagnostics()[0].message.find("limited to 2 MiB"), std::string::npos);
}

TEST(Loader, OverlayFileReplacesAFolderOfTheSameName) {
  TempDir dir("overlay-over-folder");
  dir.Write("demo/Odd.action/Inner.action", kOpen);
  SourceOverlays overlays;
  std::string odd = kOpen;
  odd.replace(odd.find("Open"), 4, "Odd");
  overlays.Set((dir.path() / "demo/Odd.action").string(), odd);
  LoadOptions options;
  options.paths = {dir.path().string()};
  options.overlays = &overlays;
  DiagnosticSink sink;
  ModelSet set = LoadModels(options, sink);
  ASSERT_EQ(set.files.size(), 1u);
  EXPECT_EQ(set.sources.file(set.files[0].id).text(), odd);
  EXPECT_TRUE(sink.diagnostics().empty());
}

}  // namespace
}  // namespace lr

// --- trees kept between loads (ParseCache) ---

namespace parse_cache {

lr::ModelSet LoadWith(lr::SourceOverlays& overlays, lr::ParseCache& cache, lr::DiagnosticSink& sink) {
  lr::LoadOptions load;
  load.paths = {"/cache-test/lib"};
  load.overlays = &overlays;
  load.use_disk = false;
  load.parse_cache = &cache;
  return lr::LoadModels(load, sink);
}

const lr::LoadedFile& FileNamed(const lr::ModelSet& models, std::string_view name) {
  for (const lr::LoadedFile& file : models.files) {
    if (file.display_path.ends_with(name)) return file;
  }
  throw std::runtime_error("no file " + std::string(name));
}

}  // namespace parse_cache

TEST(ParseCache, UnchangedFilesKeepTheirTreeAndTheirFindings) {
  using namespace parse_cache;
  lr::SourceOverlays overlays;
  overlays.Set("/cache-test/lib/a/Go.action", "package a;\naction Go { exit done: true; }\n");
  overlays.Set("/cache-test/lib/a/Bad.action", "package a;\naction Bad { exit done: 2 Nmm > 1; }\n");
  overlays.Set("/cache-test/lib/a/Run.skill", "package a;\nskill Run { outcomes done; Go go; start -> go; go:done -> done; }\n");
  lr::ParseCache cache;
  lr::DiagnosticSink first_sink;
  const lr::ModelSet first = LoadWith(overlays, cache, first_sink);
  EXPECT_EQ(cache.size(), 3u);

  // Only `Run.skill` changes: the other two trees are the same objects, and the syntax finding
  // of `Bad.action` (its unknown unit) is reported again.
  overlays.Set("/cache-test/lib/a/Run.skill", "package a;\nskill Run { outcomes done; Go g; start -> g; g:done -> done; }\n");
  lr::DiagnosticSink second_sink;
  const lr::ModelSet second = LoadWith(overlays, cache, second_sink);
  EXPECT_EQ(FileNamed(first, "Go.action").ast.get(), FileNamed(second, "Go.action").ast.get());
  EXPECT_EQ(FileNamed(first, "Bad.action").ast.get(), FileNamed(second, "Bad.action").ast.get());
  EXPECT_NE(FileNamed(first, "Run.skill").ast.get(), FileNamed(second, "Run.skill").ast.get());
  ASSERT_EQ(first_sink.diagnostics().size(), second_sink.diagnostics().size());
  for (std::size_t i = 0; i < first_sink.diagnostics().size(); ++i) {
    EXPECT_EQ(first_sink.diagnostics()[i].code, second_sink.diagnostics()[i].code);
    EXPECT_EQ(first_sink.diagnostics()[i].span, second_sink.diagnostics()[i].span);
    EXPECT_EQ(first_sink.diagnostics()[i].message, second_sink.diagnostics()[i].message);
  }
  EXPECT_EQ(second_sink.diagnostics().front().code, lr::Code::LR004);
  // The first load's trees are still whole: a snapshot an editor still reads from stays valid.
  EXPECT_EQ(std::get<lr::ast::Net>(FileNamed(first, "Run.skill").ast->model).nodes[0].name.name, "go");
}

TEST(ParseCache, AFileWhoseIdMovesIsParsedAgainAndRemovedFilesAreForgotten) {
  using namespace parse_cache;
  lr::SourceOverlays overlays;
  overlays.Set("/cache-test/lib/b/Zed.action", "package b;\naction Zed { exit done: true; }\n");
  lr::ParseCache cache;
  lr::DiagnosticSink sink;
  const lr::ModelSet first = LoadWith(overlays, cache, sink);
  // A file that sorts first shifts `Zed`'s id: its spans would point at the wrong file.
  overlays.Set("/cache-test/lib/b/Alpha.action", "package b;\naction Alpha { exit done: true; }\n");
  const lr::ModelSet second = LoadWith(overlays, cache, sink);
  const lr::LoadedFile& zed = FileNamed(second, "Zed.action");
  EXPECT_NE(FileNamed(first, "Zed.action").id, zed.id);
  EXPECT_EQ(zed.ast->file, zed.id);
  EXPECT_EQ(std::get<lr::ast::Action>(zed.ast->model).name.span.file, zed.id);
  overlays.Erase("/cache-test/lib/b/Alpha.action");
  LoadWith(overlays, cache, sink);
  EXPECT_EQ(cache.size(), 1u);
}

TEST(ParseCache, ACheckWithTheCacheFindsWhatOneWithoutFinds) {
  const std::string models = std::string(LR_SOURCE_DIR) + "/models";
  lr::ParseCache cache;
  lr::CheckOptions options = lr::CheckOptionsFor({models + "/assembly", models + "/examples/faulty"}, {models});
  const auto plain = lr::RunCheck(options);
  options.parse_cache = &cache;
  const auto cold = lr::RunCheck(options);
  const auto warm = lr::RunCheck(options);
  ASSERT_GT(plain->diagnostics.size(), 10u);
  for (const auto* run : {cold.get(), warm.get()}) {
    ASSERT_EQ(run->diagnostics.size(), plain->diagnostics.size());
    for (std::size_t i = 0; i < plain->diagnostics.size(); ++i) {
      EXPECT_EQ(run->diagnostics[i].code, plain->diagnostics[i].code);
      EXPECT_EQ(run->diagnostics[i].span, plain->diagnostics[i].span);
      EXPECT_EQ(run->diagnostics[i].message, plain->diagnostics[i].message);
    }
  }
}
