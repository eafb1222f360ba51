#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "frontend/ast_dump.h"
#include "frontend/printer.h"
#include "tests/frontend/test_util.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
using testing_util::ParseText;

std::string Format(const std::string& text) {
  auto p = ParseText(text);
  EXPECT_TRUE(p->codes.empty()) << ::testing::PrintToString(p->codes) << "\n" << text;
  return PrintModelFile(p->file, p->sources.file(0));
}

std::vector<fs::path> ShippedModels() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(LR_SOURCE_DIR) / "models")) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".cd" || ext == ".action" || ext == ".skill" || ext == ".task" ||
        ext == ".process" || ext == ".workcell") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Printer, RoundTripOverEveryShippedModel) {
  const auto files = ShippedModels();
  ASSERT_GT(files.size(), 30u);
  for (const fs::path& path : files) {
    const std::string original = Read(path);
    auto before = ParseText(original);
    ASSERT_TRUE(before->codes.empty()) << path;
    const std::string printed = PrintModelFile(before->file, before->sources.file(0));
    auto after = ParseText(printed);
    ASSERT_TRUE(after->codes.empty()) << path << "\n" << printed;
    EXPECT_EQ(DumpAst(before->file), DumpAst(after->file)) << path;
    EXPECT_EQ(PrintModelFile(after->file, after->sources.file(0)), printed)
        << "not idempotent: " << path;
  }
}

TEST(Printer, ShippedModelsAreInCanonicalLayout) {
  for (const fs::path& path : ShippedModels()) {
    const std::string original = Read(path);
    EXPECT_EQ(Format(original), original) << path << " (run `lightrocks fmt --write models`)";
  }
}

TEST(Printer, CanonicalSpacingAndParentheses) {
  const std::string messy =
      "package  a ;import b.*;\naction   A{parameters{Angle x=90deg;}execution{arm . spin((x),2 Nm);}"
      "exit done(p=1):!(arm.t()>=1 Nm)&&(true||false);}";
  const std::string expected =
      "package a;\nimport b.*;\n\naction A {\n  parameters {\n    Angle x = 90 deg;\n  }\n"
      "  execution {\n    arm.spin(x, 2 Nm);\n  }\n  exit done (p = 1): !(arm.t() >= 1 Nm) && "
      "(true || false);\n}\n";
  EXPECT_EQ(Format(messy), expected);
  EXPECT_EQ(Format(expected), expected);
}

TEST(Printer, WorkcellRobotPackageItemsRoundTrip) {
  const std::string text = R"(package cells;

workcell PandaCell {
  robot panda urdf "panda.urdf" srdf "panda.srdf" tip panda_link8 base (0 m, 0 m, 0 m);
  tool hand urdf "hand.urdf" mount "panda_link8" at (0 m, 0 m, 0.1 m) rpy (0 deg, 0 deg, -45 deg) tcp (0 m, 0 m, 0.2 m) open (40 mm, 40 mm) suction;
  allow panda_link0 with "table";
  pose pick at (0.5 m, 0 m, 0.3 m) rpy (180 deg, 0 deg, 0 deg) near (0 deg, 90 deg);
}
)";
  EXPECT_EQ(Format(text), text);
}

TEST(Printer, KeepsParenthesesThatChangeMeaning) {
  const std::string text =
      "package a;\n\naction A {\n  execution {\n    a.b(1 - 2 - 3, 1 - (2 - 3), (1 + 2) * 3, -(1 + 2));\n"
      "  }\n  exit x: (a.c() == 1) == true;\n}\n";
  EXPECT_EQ(Format(text), text);
}

TEST(Printer, KeepsCommentsAndSingleBlankLines) {
  const std::string text =
      "// header\npackage a;\n\n/* block */\nskill S {  // trailing on header\n"
      "  outcomes ok;\n\n\n\n  // before node\n  A a;  // after node\n\n  start -> a;\n"
      "  a -> ok;  /* tail */\n  // last\n}\n// end\n";
  const std::string printed = Format(text);
  for (const char* comment : {"// header", "/* block */", "// trailing on header", "// before node",
                              "// after node", "/* tail */", "// last", "// end"}) {
    EXPECT_NE(printed.find(comment), std::string::npos) << comment << "\n" << printed;
  }
  EXPECT_EQ(printed.find("\n\n\n"), std::string::npos) << printed;
  EXPECT_EQ(Format(printed), printed);
  auto a = ParseText(text);
  auto b = ParseText(printed);
  EXPECT_EQ(DumpAst(a->file), DumpAst(b->file));
}

TEST(Printer, CommentInsideAnItemStaysWithIt) {
  const std::string text =
      "package a;\n\nskill S {\n  outcomes ok;\n\n  A a;\n\n  start -> a (x = 1, // first\n"
      "    y = 2);  // second\n  a -> ok;\n}\n";
  const std::string printed = Format(text);
  EXPECT_EQ(Format(printed), printed);
  auto a = ParseText(text);
  auto b = ParseText(printed);
  EXPECT_EQ(DumpAst(a->file), DumpAst(b->file));
}

}  // namespace
}  // namespace lr
