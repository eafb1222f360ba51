// textDocument/completion on the shipped models: the handler answers from a snapshot that
// Workspace::Check built, with the document open in an edited form.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "lsp/completion.h"
#include "tests/lsp/lsp_test_client.h"

namespace lr::lsp {
namespace {

const std::string kRoot = LR_SOURCE_DIR;

using testing::ReadText;

class CompletionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    workspace_.Configure({kRoot, "models/cells/ScrewCell.workcell"}, error);
    ASSERT_EQ(error, "");
  }

  // Opens `relative` with `text`, where `|` marks the cursor (and is removed), checks the
  // workspace and asks for completions there.
  Json Complete(const std::string& relative, std::string text) {
    const std::size_t cursor = text.find('|');
    EXPECT_NE(cursor, std::string::npos);
    text.erase(cursor, 1);
    const std::string path = SourceOverlays::Key(kRoot + "/" + relative);
    documents_.clear();
    documents_[path] = Document{path, UriFromPath(path), "lightrocks", 1, text};
    snapshot_ = workspace_.Check(documents_, 1);
    RequestContext context{snapshot_.get(), documents_, workspace_, PositionEncoding::kUtf16, nullptr, Json(), false};
    const LineIndex lines(text);
    const Json params{{"textDocument", {{"uri", UriFromPath(path)}}},
                      {"position", lines.Position(static_cast<std::uint32_t>(cursor), PositionEncoding::kUtf16)}};
    return Completion(context, params);
  }

  static std::set<std::string> Labels(const Json& result) {
    std::set<std::string> labels;
    for (const Json& item : result["items"]) labels.insert(item["label"].get<std::string>());
    return labels;
  }

  static const Json* Item(const Json& result, const std::string& label) {
    for (const Json& item : result["items"]) {
      if (item["label"] == label) return &item;
    }
    return nullptr;
  }

  // Screwing.skill with `replace` put in for `original`.
  static std::string Screwing(const std::string& original, const std::string& replace) {
    std::string text = ReadText(kRoot + "/models/assembly/screwing/Screwing.skill");
    const std::size_t at = text.find(original);
    EXPECT_NE(at, std::string::npos) << original;
    return text.replace(at, original.size(), replace);
  }

  Workspace workspace_;
  std::map<std::string, Document> documents_;
  std::unique_ptr<Snapshot> snapshot_;
};

const char* const kScrewing = "models/assembly/screwing/Screwing.skill";

TEST_F(CompletionTest, OutcomesOfTheNodesModelAfterColon) {
  const Json result = Complete(kScrewing, Screwing("  spin:pushed, spin:pulled -> failed;\n",
                                                   "  spin:pushed, spin:pulled -> failed;\n  spin:|\n"));
  EXPECT_EQ(Labels(result), (std::set<std::string>{"tightened", "notTightened", "pushed", "pulled"}));
  EXPECT_EQ(result["isIncomplete"], false);
}

TEST_F(CompletionTest, OutcomesWhileTypingOne) {
  const Json result = Complete(kScrewing, Screwing("regrasp:empty", "regrasp:em|"));
  EXPECT_EQ(Labels(result), (std::set<std::string>{"closed", "empty"}));
}

TEST_F(CompletionTest, UnitsOfTheParametersDimensionInATransition) {
  const Json result = Complete(kScrewing, Screwing("start -> spin (maxTorque = torque);",
                                                   "start -> spin (maxTorque = 2 |);"));
  EXPECT_EQ(Labels(result), (std::set<std::string>{"Nm"}));
  const Json* nm = Item(result, "Nm");
  ASSERT_NE(nm, nullptr);
  EXPECT_EQ((*nm)["detail"], "Torque");
  EXPECT_EQ((*nm)["textEdit"]["newText"], "Nm");
}

TEST_F(CompletionTest, UnitsOfTheDeclaredTypeInADefault) {
  const Json result = Complete(kScrewing, Screwing("Torque torque = 2 Nm;", "Torque torque = 2 N|;"));
  EXPECT_EQ(Labels(result), (std::set<std::string>{"Nm"}));
  // The partial unit is replaced.
  const Json range = (*Item(result, "Nm"))["textEdit"]["range"];
  EXPECT_EQ(range["end"]["character"].get<int>() - range["start"]["character"].get<int>(), 1);
}

TEST_F(CompletionTest, AllUnitsWhenTheDimensionIsUnknown) {
  const Json result = Complete(kScrewing, Screwing("release -> back (angle = 90 deg);",
                                                   "release -> back (unknown = 90 |);"));
  const std::set<std::string> labels = Labels(result);
  EXPECT_TRUE(labels.count("Nm"));
  EXPECT_TRUE(labels.count("deg"));
  EXPECT_TRUE(labels.count("mm/s"));
  EXPECT_EQ(labels.size(), AllUnits().size());
}

TEST_F(CompletionTest, ParametersOfTheTargetNotYetAssigned) {
  const Json all = Complete(kScrewing, Screwing("release -> back (angle = 90 deg);", "release -> back (|);"));
  // RotateBack's `Arm arm` is a robot API parameter, bound by the workcell.
  EXPECT_EQ(Labels(all), (std::set<std::string>{"angle", "turnSpeed"}));
  EXPECT_EQ((*Item(all, "angle"))["insertText"], "angle = ");
  const Json rest =
      Complete(kScrewing, Screwing("release -> back (angle = 90 deg);", "release -> back (angle = 90 deg, |);"));
  EXPECT_EQ(Labels(rest), (std::set<std::string>{"turnSpeed"}));
}

TEST_F(CompletionTest, NodeTypesAreActionsWithImportsForTheOthers) {
  const Json result = Complete(kScrewing, Screwing("  CloseGripper regrasp;\n", "  CloseGripper regrasp;\n  |\n"));
  const std::set<std::string> labels = Labels(result);
  for (const char* visible : {"Spin", "OpenGripper", "RotateBack", "CloseGripper"}) {
    EXPECT_TRUE(labels.count(visible)) << visible;
    EXPECT_FALSE(Item(result, visible)->contains("additionalTextEdits")) << visible;
  }
  EXPECT_FALSE(labels.count("PlaceOverThread"));  // a skill: not a node of a skill
  EXPECT_FALSE(labels.count("Screwing"));
  const Json* move = Item(result, "MoveTo");  // assembly.common, not imported
  ASSERT_NE(move, nullptr);
  ASSERT_TRUE(move->contains("additionalTextEdits"));
  const Json edit = (*move)["additionalTextEdits"][0];
  EXPECT_EQ(edit["newText"], "\nimport assembly.common.MoveTo;\n");
  EXPECT_EQ(edit["range"]["start"]["line"], 2);  // after `package assembly.screwing;`
  EXPECT_TRUE(labels.count("spin"));             // node names, for a transition
  EXPECT_FALSE(labels.count("start"));           // the net has its `start ->` further down
}

TEST_F(CompletionTest, NetKeywordsBeforeTheOutcomes) {
  const Json result = Complete("models/assembly/screwing/Fresh.skill",
                               "package assembly.screwing;\n\nskill Fresh {\n  |\n}\n");
  EXPECT_EQ(Labels(result), (std::set<std::string>{"parameters", "outcomes"}));
}

TEST_F(CompletionTest, ActionKeywords) {
  const Json result = Complete("models/assembly/screwing/Fresh.action",
                               "package assembly.screwing;\n\naction Fresh {\n  |\n}\n");
  EXPECT_EQ(Labels(result), (std::set<std::string>{"parameters", "execution", "entry", "exit", "duration"}));
}

TEST_F(CompletionTest, TopOfTheFile) {
  EXPECT_EQ(Labels(Complete("models/assembly/screwing/Fresh.task", "|")),
            (std::set<std::string>{"package", "import", "task"}));
  EXPECT_EQ(Labels(Complete("models/assembly/screwing/Fresh.task", "package assembly.screwing;\nimport lbr.*;\n|")),
            (std::set<std::string>{"import", "task"}));
}

TEST_F(CompletionTest, WorkcellItemsAndTheirWords) {
  const std::string cell = "models/cells/Fresh.workcell";
  const std::set<std::string> items = Labels(Complete(cell, "workcell Fresh {\n  |\n}\n"));
  EXPECT_EQ(items, (std::set<std::string>{"robot", "tool", "box", "cylinder", "sphere", "mesh", "object",
                                          "contact", "allow", "pose", "bind"}));
  const std::set<std::string> box = Labels(Complete(cell, "workcell Fresh {\n  box table size (1 m, 1 m, 1 m) |\n}\n"));
  EXPECT_EQ(box, (std::set<std::string>{"at", "rpy"}));
}

TEST_F(CompletionTest, LengthUnitsInAWorkcellPosition) {
  const Json result = Complete("models/cells/Fresh.workcell", "workcell Fresh {\n  box table size (1 |\n}\n");
  EXPECT_EQ(Labels(result), (std::set<std::string>{"m", "cm", "mm"}));
}

TEST_F(CompletionTest, TaughtPosesOfTheConfiguredWorkcellAfterAt) {
  const Json result = Complete(kScrewing, Screwing("release -> back (angle = 90 deg);", "release -> back (angle = @|);"));
  const std::set<std::string> labels = Labels(result);
  for (const char* pose : {"home", "aboveScrew", "graspScrew", "aboveThread", "thread"}) {
    EXPECT_TRUE(labels.count(pose)) << pose;
  }
}

TEST_F(CompletionTest, MethodsOfARobotApiParameter) {
  std::string text = ReadText(kRoot + "/models/assembly/screwing/RotateBack.action");
  const std::string call = "arm.rotateTool(-angle, turnSpeed);";
  text.replace(text.find(call), call.size(), "arm.|");
  const std::set<std::string> labels = Labels(Complete("models/assembly/screwing/RotateBack.action", text));
  EXPECT_TRUE(labels.count("rotateTool"));
  EXPECT_TRUE(labels.count("rotated"));
}

TEST_F(CompletionTest, EveryPositionOfTheShippedModelsAnswers) {
  for (const char* relative : {"models/assembly/screwing/Screwing.skill", "models/assembly/screwing/RotateBack.action",
                               "models/cells/ScrewCell.workcell", "models/lbr/LBR.cd"}) {
    const std::string text = ReadText(kRoot + "/" + relative);
    const std::string path = SourceOverlays::Key(kRoot + "/" + relative);
    documents_.clear();
    documents_[path] = Document{path, UriFromPath(path), "lightrocks", 1, text};
    snapshot_ = workspace_.Check(documents_, 1);
    RequestContext context{snapshot_.get(), documents_, workspace_, PositionEncoding::kUtf16, nullptr, Json(), false};
    const LineIndex lines(text);
    for (std::uint32_t offset = 0; offset <= text.size(); ++offset) {
      const Json params{{"textDocument", {{"uri", UriFromPath(path)}}},
                        {"position", lines.Position(offset, PositionEncoding::kUtf16)}};
      const Json result = Completion(context, params);
      ASSERT_TRUE(result["items"].is_array()) << relative << " at " << offset;
    }
  }
}

TEST_F(CompletionTest, NothingInsideAComment) {
  EXPECT_TRUE(Complete(kScrewing, Screwing("  spin:tightened -> fixed;", "  // spin:|"))["items"].empty());
}

}  // namespace
}  // namespace lr::lsp


namespace lr::lsp {
namespace {

TEST(CompletionThroughTheServer, CapabilityAndOutcomesAfterTheFirstCheck) {
  testing::LspTestClient client;
  const Json init = client.Initialize(kRoot, {{"workcell", "models/cells/ScrewCell.workcell"}});
  const Json& provider = init["capabilities"]["completionProvider"];
  EXPECT_EQ(provider["triggerCharacters"], (Json::array({":", "@", "(", ","})));
  const std::string path = kRoot + "/models/assembly/screwing/Screwing.skill";
  const std::string text = ReadText(path);
  client.Notify("textDocument/didOpen", {{"textDocument",
                                          {{"uri", UriFromPath(path)}, {"languageId", "lightrocks"},
                                           {"version", 1}, {"text", text}}}});
  client.AwaitFirstCheck();
  const LineIndex lines(text);
  const auto cursor = static_cast<std::uint32_t>(text.find("spin:tightened") + 5);
  const Json result = client.Request("textDocument/completion",
                                     {{"textDocument", {{"uri", UriFromPath(path)}}},
                                      {"position", lines.Position(cursor, PositionEncoding::kUtf16)}});
  std::set<std::string> labels;
  for (const Json& item : result["items"]) labels.insert(item["label"].get<std::string>());
  EXPECT_EQ(labels, (std::set<std::string>{"tightened", "notTightened", "pushed", "pulled"}));
}

}  // namespace
}  // namespace lr::lsp
