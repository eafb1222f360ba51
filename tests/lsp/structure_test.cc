// Outline, folding ranges and semantic tokens, from the current text of an open document.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "lsp/structure.h"
#include "tests/lsp/lsp_test_client.h"

namespace lr::lsp {
namespace {

const std::string kRoot = LR_SOURCE_DIR;

using testing::ReadText;

class StructureTest : public ::testing::Test {
 protected:
  // The handler's answer for `relative` open with `text`; no check is needed.
  Json Ask(Json (*handler)(RequestContext&, const Json&), const std::string& relative, const std::string& text,
           PositionEncoding encoding = PositionEncoding::kUtf16, Json extra = Json::object()) {
    const std::string path = SourceOverlays::Key(kRoot + "/" + relative);
    documents_.clear();
    documents_[path] = Document{path, UriFromPath(path), "lightrocks", 1, text};
    RequestContext context{nullptr, documents_, workspace_, PositionEncoding::kUtf16, nullptr, Json(), false};
    context.encoding = encoding;
    Json params = std::move(extra);
    params["textDocument"] = {{"uri", UriFromPath(path)}};
    return handler(context, params);
  }

  struct Decoded {
    std::uint32_t line, start, length;
    std::string type;
    std::vector<std::string> modifiers;
    std::string text;  // of the line, under the token
  };
  // The relative encoding back to absolute tokens, with what they cover (UTF-8 text only).
  static std::vector<Decoded> Decode(const Json& result, const std::string& text) {
    std::vector<std::string> lines;
    std::stringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    std::vector<Decoded> out;
    const Json& data = result["data"];
    std::uint32_t line = 0, start = 0;
    for (std::size_t i = 0; i + 4 < data.size() + 0 && i + 5 <= data.size(); i += 5) {
      const auto delta_line = data[i].get<std::uint32_t>();
      line += delta_line;
      start = delta_line ? data[i + 1].get<std::uint32_t>() : start + data[i + 1].get<std::uint32_t>();
      Decoded d{line, start, data[i + 2].get<std::uint32_t>(), SemanticTokenTypes()[data[i + 3].get<std::size_t>()], {}, {}};
      for (std::size_t bit = 0; bit < SemanticTokenModifiers().size(); ++bit) {
        if (data[i + 4].get<unsigned>() & (1u << bit)) d.modifiers.push_back(SemanticTokenModifiers()[bit]);
      }
      if (line < lines.size()) d.text = lines[line].substr(start, d.length);
      out.push_back(d);
    }
    return out;
  }

  Workspace workspace_;
  std::map<std::string, Document> documents_;
};

const Json* Child(const Json& symbol, const std::string& name) {
  for (const Json& child : symbol["children"]) {
    if (child["name"] == name) return &child;
  }
  return nullptr;
}

TEST_F(StructureTest, OutlineOfScrewing) {
  const std::string text = ReadText(kRoot + "/models/assembly/screwing/Screwing.skill");
  const Json symbols = Ask(DocumentSymbols, "models/assembly/screwing/Screwing.skill", text);
  ASSERT_EQ(symbols.size(), 1u);
  const Json& skill = symbols[0];
  EXPECT_EQ(skill["name"], "Screwing");
  EXPECT_EQ(skill["kind"], 5);  // Class
  EXPECT_EQ(skill["detail"], "skill");
  std::vector<std::string> nodes;
  for (const Json& child : skill["children"]) {
    if (child["kind"] == 13) nodes.push_back(child["name"]);
  }
  EXPECT_EQ(nodes, (std::vector<std::string>{"spin", "release", "back", "regrasp"}));
  EXPECT_EQ((*Child(skill, "spin"))["detail"], "Spin");
  ASSERT_NE(Child(skill, "torque"), nullptr);
  EXPECT_EQ((*Child(skill, "torque"))["detail"], "Torque");
  EXPECT_EQ((*Child(skill, "fixed"))["kind"], 22);
  ASSERT_NE(Child(skill, "start -> spin"), nullptr);
  ASSERT_NE(Child(skill, "spin:tightened -> fixed"), nullptr);
  ASSERT_NE(Child(skill, "spin:pushed, spin:pulled -> failed"), nullptr);
  EXPECT_EQ((*Child(skill, "spin:tightened -> fixed"))["kind"], 24);
  // The node's selection range is its name: line 9, `  Spin spin;`.
  const Json& selection = (*Child(skill, "spin"))["selectionRange"];
  EXPECT_EQ(selection["start"], (Json{{"line", 9}, {"character", 7}}));
  EXPECT_EQ(selection["end"], (Json{{"line", 9}, {"character", 11}}));
}

TEST_F(StructureTest, OutlineFollowsTypingThroughSyntaxErrors) {
  const std::string text = "skill S {\n  outcomes ok;\n  Spin spin;\n  Spin ;\n  Grip grip;\n  start -> \n}\n";
  const Json symbols = Ask(DocumentSymbols, "models/S.skill", text);
  ASSERT_EQ(symbols.size(), 1u);
  EXPECT_NE(Child(symbols[0], "spin"), nullptr);
  EXPECT_NE(Child(symbols[0], "ok"), nullptr);
}

TEST_F(StructureTest, OutlineOfAClassDiagramActionAndWorkcell) {
  const Json diagram = Ask(DocumentSymbols, "models/lbr/LBR.cd", ReadText(kRoot + "/models/lbr/LBR.cd"));
  ASSERT_EQ(diagram.size(), 1u);
  EXPECT_EQ(diagram[0]["kind"], 2);
  const Json* arm = Child(diagram[0], "Arm");
  ASSERT_NE(arm, nullptr);
  EXPECT_EQ((*arm)["kind"], 11);
  ASSERT_NE(Child(*arm, "rotateTool"), nullptr);
  EXPECT_EQ((*Child(*arm, "rotateTool"))["detail"], "void (Angle angle, AngularVelocity speed)");

  const Json action = Ask(DocumentSymbols, "models/assembly/screwing/RotateBack.action",
                          ReadText(kRoot + "/models/assembly/screwing/RotateBack.action"));
  ASSERT_EQ(action.size(), 1u);
  EXPECT_EQ(action[0]["kind"], 12);
  EXPECT_NE(Child(action[0], "angle"), nullptr);
  ASSERT_NE(Child(action[0], "done"), nullptr);
  EXPECT_EQ((*Child(action[0], "done"))["detail"], "exit");

  const Json cell = Ask(DocumentSymbols, "models/cells/ScrewCell.workcell",
                        ReadText(kRoot + "/models/cells/ScrewCell.workcell"));
  ASSERT_EQ(cell.size(), 1u);
  ASSERT_NE(Child(cell[0], "home"), nullptr);
  EXPECT_EQ((*Child(cell[0], "home"))["kind"], 14);
  int robots = 0;
  for (const Json& child : cell[0]["children"]) robots += child["detail"] == "robot" ? 1 : 0;
  EXPECT_EQ(robots, 1);
}

TEST_F(StructureTest, FoldingRanges) {
  const std::string text =
      "// one\n"            // 0
      "// two\n"            // 1
      "package a;\n"        // 2
      "import b.C;\n"       // 3
      "import b.D;\n"       // 4
      "/* a\n"              // 5
      "   b */\n"           // 6
      "skill S {\n"         // 7
      "  parameters {\n"    // 8
      "    Length l;\n"     // 9
      "  }\n"               // 10
      "  outcomes ok; }\n"  // 11
      "// alone\n";         // 12
  const Json ranges = Ask(FoldingRanges, "models/a/S.skill", text);
  const auto has = [&](int first, int last, const char* kind) {
    for (const Json& r : ranges) {
      if (r["startLine"] == first && r["endLine"] == last && (kind ? r.value("kind", "") == kind : !r.contains("kind"))) {
        return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(has(0, 1, "comment"));
  EXPECT_TRUE(has(3, 4, "imports"));
  EXPECT_TRUE(has(5, 6, "comment"));
  EXPECT_TRUE(has(7, 11, nullptr));
  EXPECT_TRUE(has(8, 10, nullptr));
  EXPECT_EQ(ranges.size(), 5u) << ranges.dump();
}

TEST_F(StructureTest, SemanticTokensDecodeToTheExpectedTypes) {
  const std::string text =
      "package a;\n"
      "skill S {\n"
      "  parameters { Torque t = 2 Nm; }\n"
      "  outcomes ok;\n"
      "  Spin spin;\n"
      "  start -> spin (maxTorque = t);\n"
      "  spin:done -> ok; // end\n"
      "}\n";
  const std::vector<Decoded> tokens = Decode(Ask(SemanticTokensFull, "models/a/S.skill", text), text);
  std::vector<std::string> seen;
  for (const Decoded& d : tokens) {
    std::string entry = d.text + ":" + d.type;
    for (const std::string& m : d.modifiers) entry += "." + m;
    seen.push_back(entry);
  }
  const std::vector<std::string> expected{
      "package:keyword", "a:namespace", "skill:keyword", "S:class.declaration", "parameters:keyword",
      "Torque:type.defaultLibrary", "t:parameter.declaration", "=:operator", "2:number", "Nm:type.unit",
      "outcomes:keyword", "ok:enumMember.declaration", "Spin:type", "spin:variable.declaration",
      "start:keyword", "->:operator", "spin:variable", "maxTorque:parameter", "=:operator", "t:parameter",
      "spin:variable", "done:enumMember", "->:operator", "ok:enumMember", "// end:comment"};
  EXPECT_EQ(seen, expected);
}

TEST_F(StructureTest, SemanticTokensOfStereotypesAndWorkcellWords) {
  const std::string text = "<<robot>> classdiagram R {\n  interface Arm { <<ptp>> void move(Pose p); }\n}\n";
  std::vector<std::string> seen;
  for (const Decoded& d : Decode(Ask(SemanticTokensFull, "models/R.cd", text), text)) seen.push_back(d.text + ":" + d.type);
  EXPECT_EQ(seen, (std::vector<std::string>{"<<:decorator", "robot:decorator", ">>:decorator", "classdiagram:keyword",
                                            "R:class", "interface:keyword", "Arm:type", "<<:decorator",
                                            "ptp:decorator", ">>:decorator", "void:keyword", "move:method",
                                            "Pose:type", "p:parameter"}));
  const std::string cell = "workcell C {\n  pose home joints (0 deg);\n}\n";
  seen.clear();
  for (const Decoded& d : Decode(Ask(SemanticTokensFull, "models/C.workcell", cell), cell)) seen.push_back(d.text + ":" + d.type);
  EXPECT_EQ(seen, (std::vector<std::string>{"workcell:keyword", "C:class", "pose:keyword", "home:variable",
                                            "joints:keyword", "0:number", "deg:type"}));
}

TEST_F(StructureTest, MultiLineCommentsSplitPerLineInUtf16) {
  const std::string text = "/* \xC3\xA9t\xC3\xA9\n  \xF0\x9F\xA4\x96 */\nskill S { outcomes ok; }\n";
  const Json utf16 = Ask(SemanticTokensFull, "models/S.skill", text);
  const Json& data = utf16["data"];
  ASSERT_GE(data.size(), 10u);
  // `/* été` is 6 UTF-16 units on line 0; `  🤖 */` 7 (a surrogate pair) on line 1.
  EXPECT_EQ((std::vector<int>{data[0], data[1], data[2], data[3]}), (std::vector<int>{0, 0, 6, 11}));
  EXPECT_EQ((std::vector<int>{data[5], data[6], data[7], data[8]}), (std::vector<int>{1, 0, 7, 11}));
  const Json utf8 = Ask(SemanticTokensFull, "models/S.skill", text, PositionEncoding::kUtf8);
  EXPECT_EQ(utf8["data"][2], 8);
  EXPECT_EQ(utf8["data"][7], 9);
}

TEST_F(StructureTest, SemanticTokensOfARange) {
  const std::string text = "skill S {\n  outcomes ok;\n  Spin spin;\n}\n";
  const Json result = Ask(SemanticTokensRange, "models/S.skill", text, PositionEncoding::kUtf16,
                          {{"range", {{"start", {{"line", 2}, {"character", 0}}}, {"end", {{"line", 3}, {"character", 0}}}}}});
  std::vector<std::string> seen;
  for (const Decoded& d : Decode(result, text)) seen.push_back(d.text + ":" + d.type);
  EXPECT_EQ(seen, (std::vector<std::string>{"Spin:type", "spin:variable"}));
  // The first token is relative to the document's start.
  EXPECT_EQ(result["data"][0], 2);
}

TEST_F(StructureTest, EveryPrefixOfAModelAnswers) {
  // What an editor sends while the file is typed from the top: nothing throws, tokens decode.
  for (const char* relative : {"models/assembly/screwing/Screwing.skill", "models/cells/ScrewCell.workcell",
                               "models/lbr/LBR.cd", "models/assembly/screwing/RotateBack.action"}) {
    const std::string text = ReadText(kRoot + "/" + relative);
    for (std::size_t size = 0; size <= text.size(); size += 7) {
      const std::string prefix = text.substr(0, size);
      ASSERT_TRUE(Ask(DocumentSymbols, relative, prefix).is_array());
      ASSERT_TRUE(Ask(FoldingRanges, relative, prefix).is_array());
      const Json tokens = Ask(SemanticTokensFull, relative, prefix);
      ASSERT_EQ(tokens["data"].size() % 5, 0u);
      for (const Decoded& d : Decode(tokens, prefix)) ASSERT_GT(d.length, 0u) << relative << " " << size;
    }
  }
}

TEST(StructureCapabilities, LegendIsDeclared) {
  FeatureTable table;
  RegisterStructure(table);
  EXPECT_TRUE(table.requests.count("textDocument/documentSymbol"));
  EXPECT_TRUE(table.requests.count("textDocument/foldingRange"));
  EXPECT_TRUE(table.requests.count("textDocument/semanticTokens/full"));
  const Json& legend = table.capabilities["semanticTokensProvider"]["legend"];
  EXPECT_EQ(legend["tokenTypes"].get<std::vector<std::string>>(), SemanticTokenTypes());
  EXPECT_EQ(legend["tokenModifiers"].get<std::vector<std::string>>(), SemanticTokenModifiers());
}

}  // namespace
}  // namespace lr::lsp


namespace lr::lsp {
namespace {

TEST(StructureThroughTheServer, OutlineAndTokensOfAnOpenDocument) {
  testing::LspTestClient client;
  const Json init = client.Initialize(kRoot);
  EXPECT_EQ(init["capabilities"]["semanticTokensProvider"]["legend"]["tokenTypes"].get<std::vector<std::string>>(),
            SemanticTokenTypes());
  EXPECT_EQ(init["capabilities"]["documentSymbolProvider"], true);
  EXPECT_EQ(init["capabilities"]["foldingRangeProvider"], true);
  const std::string path = kRoot + "/models/Scratch.skill";
  const std::string text = "skill Scratch {\n  outcomes ok;\n  Spin spin;\n}\n";
  client.Notify("textDocument/didOpen", {{"textDocument",
                                          {{"uri", UriFromPath(path)}, {"languageId", "lightrocks"},
                                           {"version", 1}, {"text", text}}}});
  // No check is needed: the outline is of the open text.
  const Json symbols = client.Request("textDocument/documentSymbol", {{"textDocument", {{"uri", UriFromPath(path)}}}});
  ASSERT_EQ(symbols.size(), 1u);
  EXPECT_EQ(symbols[0]["name"], "Scratch");
  EXPECT_NE(Child(symbols[0], "spin"), nullptr);
  const Json tokens = client.Request("textDocument/semanticTokens/full", {{"textDocument", {{"uri", UriFromPath(path)}}}});
  EXPECT_EQ(tokens["data"].size(), 5u * 6);  // skill Scratch outcomes ok Spin spin
}

}  // namespace
}  // namespace lr::lsp
