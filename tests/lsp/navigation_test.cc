// Go to definition, references, rename and hover through the language server, on the shipped
// models with the screwing cell configured.
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "lsp/index.h"
#include "tests/lsp/lsp_test_client.h"

namespace lr::lsp {
namespace {

using testing::LspTestClient;

const std::string kSource = LR_SOURCE_DIR;
const std::string kModels = kSource + "/models";
const std::string kScrewing = kModels + "/assembly/screwing/Screwing.skill";
const std::string kSpin = kModels + "/assembly/screwing/Spin.action";
const std::string kMoveHome = kModels + "/assembly/common/MoveHome.skill";
const std::string kScrewCell = kModels + "/cells/ScrewCell.workcell";
const std::string kIiwa = kModels + "/robots/iiwa14.urdf";

using testing::ReadText;

// The byte offset of the `nth` occurrence of `needle` in `text`, plus `delta`.
std::uint32_t OffsetOf(const std::string& text, const std::string& needle, int nth = 0, int delta = 0) {
  std::size_t at = text.find(needle);
  for (int i = 0; i < nth && at != std::string::npos; ++i) at = text.find(needle, at + 1);
  if (at == std::string::npos) ADD_FAILURE() << "`" << needle << "` not found";
  return static_cast<std::uint32_t>(at == std::string::npos ? 0 : at + delta);
}

Json PositionIn(const std::string& path, const std::string& needle, int nth = 0, int delta = 0) {
  const std::string text = ReadText(path);
  return LineIndex(text).Position(OffsetOf(text, needle, nth, delta), PositionEncoding::kUtf16);
}

Json RangeIn(const std::string& path, const std::string& needle, std::size_t length, int nth = 0, int delta = 0) {
  const std::string text = ReadText(path);
  const std::uint32_t begin = OffsetOf(text, needle, nth, delta);
  return LineIndex(text).Range(begin, begin + static_cast<std::uint32_t>(length), PositionEncoding::kUtf16);
}

Json At(const std::string& path, const Json& position) {
  return {{"textDocument", {{"uri", UriFromPath(path)}}}, {"position", position}};
}

class NavigationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    client_ = new LspTestClient();
    const Json result = client_->Initialize(kSource, {{"workcell", "models/cells/ScrewCell.workcell"}});
    capabilities_ = result["capabilities"];
    client_->AwaitCurrent(kScrewing);
  }
  static void TearDownTestSuite() {
    delete client_;
    client_ = nullptr;
  }
  static LspTestClient* client_;
  static Json capabilities_;
};

LspTestClient* NavigationTest::client_ = nullptr;
Json NavigationTest::capabilities_;

TEST_F(NavigationTest, AnnouncesItsCapabilities) {
  EXPECT_EQ(capabilities_["definitionProvider"], true);
  EXPECT_EQ(capabilities_["referencesProvider"], true);
  EXPECT_EQ(capabilities_["hoverProvider"], true);
  EXPECT_EQ(capabilities_["renameProvider"]["prepareProvider"], true);
}

TEST_F(NavigationTest, DefinitionOfANodeTypeIsTheActionsName) {
  const Json location = client_->Request("textDocument/definition", At(kScrewing, PositionIn(kScrewing, "Spin spin;", 0, 2)));
  ASSERT_TRUE(location.is_object()) << location;
  EXPECT_EQ(location["uri"], UriFromPath(kSpin));
  EXPECT_EQ(location["range"], RangeIn(kSpin, "action Spin", 4, 0, 7));
}

TEST_F(NavigationTest, DefinitionOfAnOutcomeUseIsTheExitOfTheNodesAction) {
  const Json location =
      client_->Request("textDocument/definition", At(kScrewing, PositionIn(kScrewing, "spin:tightened", 0, 6)));
  ASSERT_TRUE(location.is_object()) << location;
  EXPECT_EQ(location["uri"], UriFromPath(kSpin));
  EXPECT_EQ(location["range"], RangeIn(kSpin, "exit tightened", 9, 0, 5));
}

TEST_F(NavigationTest, DefinitionOfATransitionTargetIsTheNode) {
  const Json location =
      client_->Request("textDocument/definition", At(kScrewing, PositionIn(kScrewing, "-> back", 0, 4)));
  ASSERT_TRUE(location.is_object()) << location;
  EXPECT_EQ(location["uri"], UriFromPath(kScrewing));
  EXPECT_EQ(location["range"], RangeIn(kScrewing, "RotateBack back;", 4, 0, 11));
}

TEST_F(NavigationTest, DefinitionOfAnAssignedParameterIsInTheTargetNodesModel) {
  const Json location =
      client_->Request("textDocument/definition", At(kScrewing, PositionIn(kScrewing, "(maxTorque", 0, 1)));
  ASSERT_TRUE(location.is_object()) << location;
  EXPECT_EQ(location["uri"], UriFromPath(kSpin));
  EXPECT_EQ(location["range"], RangeIn(kSpin, "Torque maxTorque", 9, 0, 7));
}

TEST_F(NavigationTest, DefinitionOfATaughtPoseIsInTheConfiguredWorkcell) {
  const Json location = client_->Request("textDocument/definition", At(kMoveHome, PositionIn(kMoveHome, "@home", 0, 2)));
  ASSERT_TRUE(location.is_object()) << location;
  EXPECT_EQ(location["uri"], UriFromPath(kScrewCell));
  EXPECT_EQ(location["range"], RangeIn(kScrewCell, "pose home", 4, 0, 5));
}

TEST_F(NavigationTest, DefinitionOfAMountLinkIsInTheUrdf) {
  const Json location =
      client_->Request("textDocument/definition", At(kScrewCell, PositionIn(kScrewCell, "mount iiwa_link_ee", 0, 8)));
  ASSERT_TRUE(location.is_object()) << location;
  EXPECT_EQ(location["uri"], UriFromPath(kIiwa));
  EXPECT_EQ(location["range"], RangeIn(kIiwa, "<link name=\"iiwa_link_ee\"", 12, 0, 12));
}

TEST_F(NavigationTest, DefinitionOfAMethodCallIsTheMethod) {
  const Json location = client_->Request("textDocument/definition", At(kSpin, PositionIn(kSpin, "arm.spin(", 0, 5)));
  ASSERT_TRUE(location.is_object()) << location;
  EXPECT_EQ(location["uri"], UriFromPath(kModels + "/lbr/LBR.cd"));
}

TEST_F(NavigationTest, DefinitionOfAParameterTypeAndAnImport) {
  const std::string lbr = kModels + "/lbr/LBR.cd";
  const Json type = client_->Request("textDocument/definition", At(kSpin, PositionIn(kSpin, "Arm arm;", 0, 1)));
  ASSERT_TRUE(type.is_object()) << type;
  EXPECT_EQ(type["uri"], UriFromPath(lbr));
  EXPECT_EQ(type["range"], RangeIn(lbr, "interface Arm", 3, 0, 10));
  const Json import = client_->Request("textDocument/definition", At(kScrewCell, PositionIn(kScrewCell, "import lbr.LBR;", 0, 12)));
  ASSERT_TRUE(import.is_object()) << import;
  EXPECT_EQ(import["uri"], UriFromPath(lbr));
}

TEST_F(NavigationTest, NothingToDefineOnAKeyword) {
  EXPECT_TRUE(client_->Request("textDocument/definition", At(kScrewing, PositionIn(kScrewing, "skill", 0, 1))).is_null());
}

TEST_F(NavigationTest, ReferencesOfAParameter) {
  const Json params = At(kSpin, PositionIn(kSpin, "Torque maxTorque", 0, 9));
  Json without = params;
  without["context"] = {{"includeDeclaration", false}};
  const Json uses = client_->Request("textDocument/references", without);
  ASSERT_TRUE(uses.is_array()) << uses;
  const auto has = [&](const Json& list, const std::string& path, const Json& range) {
    for (const Json& location : list) {
      if (location["uri"] == UriFromPath(path) && location["range"] == range) return true;
    }
    return false;
  };
  // The call, the two exit conditions and the two assignments in Screwing.
  EXPECT_EQ(uses.size(), 5u) << uses.dump(1);
  EXPECT_TRUE(has(uses, kSpin, RangeIn(kSpin, "angle, maxTorque", 9, 0, 7)));
  EXPECT_TRUE(has(uses, kSpin, RangeIn(kSpin, ">= maxTorque", 9, 0, 3)));
  EXPECT_TRUE(has(uses, kSpin, RangeIn(kSpin, "< maxTorque", 9, 0, 2)));
  EXPECT_TRUE(has(uses, kScrewing, RangeIn(kScrewing, "(maxTorque", 9, 0, 1)));
  EXPECT_TRUE(has(uses, kScrewing, RangeIn(kScrewing, "(maxTorque", 9, 1, 1)));
  EXPECT_FALSE(has(uses, kSpin, RangeIn(kSpin, "Torque maxTorque", 9, 0, 7)));

  Json with = params;
  with["context"] = {{"includeDeclaration", true}};
  const Json all = client_->Request("textDocument/references", with);
  EXPECT_EQ(all.size(), 6u);
  EXPECT_TRUE(has(all, kSpin, RangeIn(kSpin, "Torque maxTorque", 9, 0, 7)));
}

TEST_F(NavigationTest, RenameANodeEditsEveryUse) {
  const Json position = PositionIn(kScrewing, "Spin spin;", 0, 6);
  const Json prepared = client_->Request("textDocument/prepareRename", At(kScrewing, position));
  EXPECT_EQ(prepared["placeholder"], "spin");
  EXPECT_EQ(prepared["range"], RangeIn(kScrewing, "Spin spin;", 4, 0, 5));

  Json params = At(kScrewing, position);
  params["newName"] = "turn";
  const Json edit = client_->Request("textDocument/rename", params);
  ASSERT_TRUE(edit.contains("documentChanges")) << edit;
  ASSERT_EQ(edit["documentChanges"].size(), 1u) << edit.dump(1);
  const Json& change = edit["documentChanges"][0];
  EXPECT_EQ(change["textDocument"]["uri"], UriFromPath(kScrewing));
  // The declaration and six uses: `start -> spin`, four sources and `regrasp:closed -> spin`.
  ASSERT_EQ(change["edits"].size(), 7u) << change.dump(1);
  std::string text = ReadText(kScrewing);
  const LineIndex lines(text);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> spans;
  for (const Json& e : change["edits"]) {
    EXPECT_EQ(e["newText"], "turn");
    spans.emplace_back(lines.Offset(e["range"]["start"], PositionEncoding::kUtf16),
                       lines.Offset(e["range"]["end"], PositionEncoding::kUtf16));
  }
  std::sort(spans.rbegin(), spans.rend());
  for (const auto& [begin, end] : spans) {
    EXPECT_EQ(text.substr(begin, end - begin), "spin");
    text.replace(begin, end - begin, "turn");
  }
  EXPECT_EQ(text.find("spin;"), std::string::npos);
  EXPECT_NE(text.find("turn:tightened -> fixed;"), std::string::npos);
  EXPECT_NE(text.find("regrasp:closed -> turn (maxTorque = torque);"), std::string::npos);
}

TEST_F(NavigationTest, RenameRefusesAClashAKeywordAndANonIdentifier) {
  Json params = At(kScrewing, PositionIn(kScrewing, "Spin spin;", 0, 6));
  for (const std::string name : {"release", "fixed", "torque", "start", "2spin", "a-b", ""}) {
    params["newName"] = name;
    const Json answer = client_->RequestMessage("textDocument/rename", params);
    ASSERT_TRUE(answer.contains("error")) << name << ": " << answer;
    EXPECT_EQ(answer["error"]["code"], kRequestFailed) << name;
  }
}

TEST_F(NavigationTest, RenameAModelRenamesItsFile) {
  Json params = At(kScrewing, PositionIn(kScrewing, "Spin spin;", 0, 1));
  params["newName"] = "Twist";
  const Json edit = client_->Request("textDocument/rename", params);
  const Json& changes = edit["documentChanges"];
  ASSERT_TRUE(changes.is_array()) << edit;
  const Json& last = changes.back();
  EXPECT_EQ(last["kind"], "rename");
  EXPECT_EQ(last["oldUri"], UriFromPath(kSpin));
  EXPECT_EQ(last["newUri"], UriFromPath(kModels + "/assembly/screwing/Twist.action"));
  std::set<std::string> uris;
  std::size_t edits = 0;
  for (std::size_t i = 0; i + 1 < changes.size(); ++i) {
    uris.insert(changes[i]["textDocument"]["uri"].get<std::string>());
    edits += changes[i]["edits"].size();
  }
  EXPECT_EQ(uris, (std::set<std::string>{UriFromPath(kScrewing), UriFromPath(kSpin)}));
  EXPECT_EQ(edits, 2u);  // `action Spin` and `Spin spin;`

  params["newName"] = "RotateBack";  // another model of assembly.screwing
  const Json clash = client_->RequestMessage("textDocument/rename", params);
  ASSERT_TRUE(clash.contains("error")) << clash;
  EXPECT_EQ(clash["error"]["code"], kRequestFailed);
}

TEST_F(NavigationTest, RenameATaughtPoseEditsTheWorkcellAndItsUses) {
  Json params = At(kMoveHome, PositionIn(kMoveHome, "@home", 0, 1));
  params["newName"] = "rest";
  const Json edit = client_->Request("textDocument/rename", params);
  std::set<std::string> uris;
  for (const Json& change : edit["documentChanges"]) uris.insert(change["textDocument"]["uri"].get<std::string>());
  EXPECT_TRUE(uris.count(UriFromPath(kScrewCell))) << edit.dump(1);
  EXPECT_TRUE(uris.count(UriFromPath(kMoveHome))) << edit.dump(1);
  params["newName"] = "thread";
  const Json clash = client_->RequestMessage("textDocument/rename", params);
  ASSERT_TRUE(clash.contains("error")) << clash;
  EXPECT_EQ(clash["error"]["code"], kRequestFailed);
}

TEST_F(NavigationTest, HoverOnAQuantityGivesItsSiValue) {
  const Json hover = client_->Request("textDocument/hover", At(kScrewing, PositionIn(kScrewing, "90 deg", 0, 1)));
  ASSERT_TRUE(hover.is_object()) << hover;
  EXPECT_EQ(hover["contents"]["kind"], "markdown");
  const std::string text = hover["contents"]["value"];
  EXPECT_NE(text.find("1.5708 rad"), std::string::npos) << text;
  EXPECT_EQ(hover["range"], RangeIn(kScrewing, "90 deg", 6));
}

TEST_F(NavigationTest, HoverOnANodeListsItsOutcomesAndParameters) {
  const Json hover = client_->Request("textDocument/hover", At(kScrewing, PositionIn(kScrewing, "Spin spin;", 0, 6)));
  ASSERT_TRUE(hover.is_object()) << hover;
  const std::string text = hover["contents"]["value"];
  EXPECT_NE(text.find("**action** `assembly.screwing.Spin`"), std::string::npos) << text;
  EXPECT_NE(text.find("`tightened` (p = 0.7)"), std::string::npos) << text;
  EXPECT_NE(text.find("`notTightened` (p = 0.2)"), std::string::npos) << text;
  EXPECT_NE(text.find("`maxTorque`: `Torque` (N·m) = `2 Nm`"), std::string::npos) << text;
}

TEST_F(NavigationTest, HoverOnAnOutcomeSaysWhereAndHowLikely) {
  const Json hover =
      client_->Request("textDocument/hover", At(kScrewing, PositionIn(kScrewing, "spin:notTightened", 0, 6)));
  ASSERT_TRUE(hover.is_object()) << hover;
  const std::string text = hover["contents"]["value"];
  EXPECT_NE(text.find("Spin.action:"), std::string::npos) << text;
  EXPECT_NE(text.find("p = 0.2"), std::string::npos) << text;
}

TEST_F(NavigationTest, HoverOnAMethodCallGivesItsSignature) {
  const Json hover = client_->Request("textDocument/hover", At(kSpin, PositionIn(kSpin, "arm.spin(", 0, 5)));
  ASSERT_TRUE(hover.is_object()) << hover;
  const std::string text = hover["contents"]["value"];
  EXPECT_NE(text.find("spin(Angle"), std::string::npos) << text;
  EXPECT_NE(text.find("lbr.LBR.Arm"), std::string::npos) << text;
}

TEST_F(NavigationTest, HoverOnATaughtPoseShowsItsLine) {
  const Json hover = client_->Request("textDocument/hover", At(kMoveHome, PositionIn(kMoveHome, "@home", 0, 2)));
  ASSERT_TRUE(hover.is_object()) << hover;
  const std::string text = hover["contents"]["value"];
  EXPECT_NE(text.find("pose home joints (0 deg, 30 deg"), std::string::npos) << text;
  // With the workcell configured, the kinematic cell's verdict: a joint pose is reached as taught.
  EXPECT_NE(text.find("IK: reachable, collision-free"), std::string::npos) << text;
  EXPECT_NE(text.find("Joints: (0.0, 30.0, 0.0, -60.0, 0.0, 90.0, 0.0) deg"), std::string::npos) << text;
}

TEST_F(NavigationTest, HoverOnACartesianPoseInTheWorkcellGivesItsIkSolution) {
  const Json hover = client_->Request("textDocument/hover",
                                      At(kScrewCell, PositionIn(kScrewCell, "aboveScrew", 0, 2)));
  ASSERT_TRUE(hover.is_object()) << hover;
  const std::string text = hover["contents"]["value"];
  EXPECT_NE(text.find("IK: reachable, collision-free (solved from `home`)"), std::string::npos) << text;
  EXPECT_NE(text.find("Joints: ("), std::string::npos) << text;
}

// An edit the checker has not caught up with: a rename computed from the last check would edit
// the wrong places, so it is refused as ContentModified, and definition answers nothing. The
// checker waits 2 s after a change here, so the requests certainly come before it.
TEST(NavigationWhileTheTextChanges, RenameOfAStaleTextIsContentModified) {
  testing::LspTestClient client(std::chrono::milliseconds(2000));
  client.Initialize(kSource);
  const std::string text = ReadText(kScrewing);
  client.OpenAndWait(kScrewing, text);
  client.Notify("textDocument/didChange",
                {{"textDocument", {{"uri", UriFromPath(kScrewing)}, {"version", 2}}},
                 {"contentChanges", Json::array({{{"text", "\n" + text}}})}});
  Json params = At(kScrewing, PositionIn(kScrewing, "Spin spin;", 0, 6));
  params["newName"] = "turn";
  const Json answer = client.RequestMessage("textDocument/rename", params);
  ASSERT_TRUE(answer.contains("error")) << answer;
  EXPECT_EQ(answer["error"]["code"], error_code::kContentModified);
  EXPECT_TRUE(client.Request("textDocument/definition", params).is_null());
  // Once the check has seen the new text, the rename goes through (one line further down).
  client.AwaitCurrent(kScrewing);
  params["position"]["line"] = params["position"]["line"].get<int>() + 1;
  const Json edit = client.Request("textDocument/rename", params);
  EXPECT_TRUE(edit.contains("documentChanges")) << edit;
}

}  // namespace
}  // namespace lr::lsp
