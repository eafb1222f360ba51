// `lightrocks lsp` driven over real pipes, as an editor drives it: the lifecycle, diagnostics as
// you type with their quick fixes, formatting, the net diagram, and input that must not break
// or block it (malformed messages, unknown methods, a 50 MB buffer, files outside the roots,
// edits while a check runs, cancellation).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "stdio_client.h"

namespace lr::test {
namespace {

namespace fs = std::filesystem;

const std::string kRoot = LR_SOURCE_DIR;
const std::string kScrewing = kRoot + "/models/assembly/screwing/Screwing.skill";

std::string Uri(const std::string& path) { return "file://" + path; }

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Session {
  StdioClient client{{LR_BINARY, "lsp"}};

  Json Initialize(Json init_options = Json::object()) {
    const int id = client.Request("initialize", {{"processId", nullptr},
                                                 {"rootUri", Uri(kRoot)},
                                                 {"capabilities", Json::object()},
                                                 {"initializationOptions", init_options}});
    std::optional<Json> response = client.Response(id);
    EXPECT_TRUE(response.has_value());
    client.Notify("initialized", Json::object());
    return response ? *response : Json();
  }
  void Open(const std::string& path, const std::string& text, int version = 1) {
    client.Notify("textDocument/didOpen", {{"textDocument", {{"uri", Uri(path)},
                                                             {"languageId", "lightrocks"},
                                                             {"version", version},
                                                             {"text", text}}}});
  }
  void ChangeAll(const std::string& path, const std::string& text, int version) {
    client.Notify("textDocument/didChange",
                  {{"textDocument", {{"uri", Uri(path)}, {"version", version}}},
                   {"contentChanges", Json::array({{{"text", text}}})}});
  }
  // The next diagnostics of `path` that satisfy `wanted`.
  std::optional<Json> Diagnostics(const std::string& path, const std::function<bool(const Json&)>& wanted) {
    std::optional<Json> message = client.WaitFor([&](const Json& m) {
      return m.value("method", "") == "textDocument/publishDiagnostics" &&
             m["params"]["uri"] == Uri(path) && wanted(m["params"]["diagnostics"]);
    });
    return message ? std::optional<Json>((*message)["params"]["diagnostics"]) : std::nullopt;
  }
  int Shutdown() {
    const int id = client.Request("shutdown", nullptr);
    EXPECT_TRUE(client.Response(id).has_value());
    client.Notify("exit", nullptr);
    return client.ExitStatus().value_or(-1);
  }
};

bool HasCode(const Json& diagnostics, const std::string& code) {
  for (const Json& d : diagnostics) {
    if (d.value("code", "") == code) return true;
  }
  return false;
}

TEST(LspStdio, InitializeAdvertisesTheFeaturesAndExitsCleanly) {
  Session s;
  const Json response = s.Initialize();
  const Json& caps = response["result"]["capabilities"];
  EXPECT_EQ(caps["textDocumentSync"]["change"], 2);
  EXPECT_TRUE(caps.contains("codeActionProvider"));
  EXPECT_TRUE(caps["documentFormattingProvider"].get<bool>());
  EXPECT_EQ(caps["executeCommandProvider"]["commands"][0], "lightrocks.verify");
  EXPECT_EQ(response["result"]["serverInfo"]["name"], "lightrocks");
  EXPECT_EQ(s.Shutdown(), 0);
}

TEST(LspStdio, ExitWithoutShutdownIsExitCodeOneAndTheEndOfInputEndsTheServer) {
  {
    Session s;
    s.Initialize();
    s.client.Notify("exit", nullptr);
    EXPECT_EQ(s.client.ExitStatus(), 1);
  }
  {
    Session s;
    s.Initialize();
    s.client.CloseInput();
    EXPECT_EQ(s.client.ExitStatus(), 1);
  }
}

TEST(LspStdio, AMistakeTypedIsADiagnosticWhoseQuickFixMakesItGo) {
  Session s;
  s.Initialize();
  const std::string text = Read(kScrewing);
  ASSERT_NE(text.find("= 2 Nm;"), std::string::npos);
  s.Open(kScrewing, text);
  // The shipped skill has one note (LR409, its regrasp loop) and nothing else.
  const auto only_the_note = [](const Json& d) { return d.size() == 1 && HasCode(d, "LR409"); };
  ASSERT_TRUE(s.Diagnostics(kScrewing, only_the_note).has_value());

  std::string broken = text;
  broken.replace(broken.find("= 2 Nm;"), 7, "= 2 Nmm;");
  s.ChangeAll(kScrewing, broken, 2);
  const std::optional<Json> diagnostics =
      s.Diagnostics(kScrewing, [](const Json& d) { return HasCode(d, "LR004"); });
  ASSERT_TRUE(diagnostics.has_value());
  Json lr004;
  for (const Json& d : *diagnostics) if (d["code"] == "LR004") lr004 = d;
  EXPECT_EQ(lr004["severity"], 1);
  EXPECT_NE(lr004["message"].get<std::string>().find("unknown unit `Nmm`"), std::string::npos);
  EXPECT_NE(lr004["codeDescription"]["href"].get<std::string>().find("diagnostics.md#LR004"),
            std::string::npos);

  const int id = s.client.Request("textDocument/codeAction",
                                  {{"textDocument", {{"uri", Uri(kScrewing)}}},
                                   {"range", lr004["range"]},
                                   {"context", {{"diagnostics", Json::array({lr004})}}}});
  const std::optional<Json> actions = s.client.Response(id);
  ASSERT_TRUE(actions.has_value());
  ASSERT_FALSE((*actions)["result"].empty()) << actions->dump();
  const Json& action = (*actions)["result"][0];
  EXPECT_EQ(action["kind"], "quickfix");
  const Json& edit = action["edit"]["changes"][Uri(kScrewing)][0];
  EXPECT_EQ(edit["newText"], "Nm");
  // Apply the edit as the editor would: the range is on one line.
  std::istringstream lines(broken);
  std::string fixed, line;
  for (int n = 0; std::getline(lines, line); ++n) {
    if (n == edit["range"]["start"]["line"]) {
      line.replace(edit["range"]["start"]["character"].get<std::size_t>(),
                   edit["range"]["end"]["character"].get<std::size_t>() -
                       edit["range"]["start"]["character"].get<std::size_t>(),
                   edit["newText"].get<std::string>());
    }
    fixed += line + "\n";
  }
  EXPECT_EQ(fixed, text);
  s.ChangeAll(kScrewing, fixed, 3);
  EXPECT_TRUE(s.Diagnostics(kScrewing, only_the_note).has_value());
  EXPECT_EQ(s.Shutdown(), 0);
}

TEST(LspStdio, FormattingGivesTheCanonicalLayout) {
  Session s;
  s.Initialize();
  const std::string text = Read(kScrewing);
  std::string messy = text;
  messy.replace(messy.find("  Spin spin;"), 12, "Spin      spin ;");
  s.Open(kScrewing, messy);
  const int id = s.client.Request("textDocument/formatting",
                                  {{"textDocument", {{"uri", Uri(kScrewing)}}},
                                   {"options", {{"tabSize", 2}, {"insertSpaces", true}}}});
  const std::optional<Json> response = s.client.Response(id);
  ASSERT_TRUE(response.has_value());
  const Json& edits = (*response)["result"];
  ASSERT_EQ(edits.size(), 1u) << response->dump();
  // The one edit covers the changed line only.
  EXPECT_EQ(edits[0]["range"]["start"]["line"], edits[0]["range"]["end"]["line"]);
  EXPECT_NE(edits[0]["newText"].get<std::string>().find("Spin"), std::string::npos);
  EXPECT_EQ(s.Shutdown(), 0);
}

TEST(LspStdio, NetDiagramOfTheModelUnderTheCursorIsAnSvg) {
  Session s;
  s.Initialize();
  s.Open(kScrewing, Read(kScrewing));
  ASSERT_TRUE(s.Diagnostics(kScrewing, [](const Json&) { return true; }).has_value());
  const int id = s.client.Request("lightrocks/netDiagram", {{"textDocument", {{"uri", Uri(kScrewing)}}},
                                                             {"position", {{"line", 10}, {"character", 2}}}});
  const std::optional<Json> response = s.client.Response(id);
  ASSERT_TRUE(response.has_value());
  const Json& result = (*response)["result"];
  EXPECT_EQ(result["model"], "assembly.screwing.Screwing");
  EXPECT_EQ(result["kind"], "skill");
  const std::string svg = result["svg"];
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  for (const char* node : {"spin", "release", "back", "regrasp", "fixed", "failed"}) {
    EXPECT_NE(svg.find(node), std::string::npos) << node;
  }
  EXPECT_EQ(s.Shutdown(), 0);
}

TEST(LspStdio, MalformedMessagesAndUnknownMethodsGetAnswersNotACrash) {
  Session s;
  // A request before `initialize`.
  int id = s.client.Request("textDocument/hover", Json::object());
  std::optional<Json> response = s.client.Response(id);
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ((*response)["error"]["code"], -32002);
  s.Initialize();
  // A header without a length, a length that is no number, a body that is no JSON, JSON that
  // is no object, a request without a method, an unknown method, params of the wrong type.
  s.client.SendRaw("X-Nonsense: 1\r\n\r\n");
  s.client.SendRaw("Content-Length: many\r\n\r\n");
  s.client.SendRaw("Content-Length: 5\r\n\r\n{{{{{");
  s.client.SendRaw("Content-Length: 2\r\n\r\n[]");
  s.client.Send({{"jsonrpc", "2.0"}, {"id", 900}});
  id = s.client.Request("textDocument/noSuchThing", Json::object());
  response = s.client.Response(id);
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ((*response)["error"]["code"], -32601);
  id = s.client.Request("textDocument/codeAction", {{"textDocument", 42}});
  response = s.client.Response(id);
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ((*response)["error"]["code"], -32602);
  id = s.client.Request("textDocument/formatting", {{"textDocument", {{"uri", "untitled:1"}}}});
  response = s.client.Response(id);
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ((*response)["error"]["code"], -32602);
  EXPECT_EQ(s.Shutdown(), 0);
}

TEST(LspStdio, CancelledRequestIsAnsweredAsCancelled) {
  Session s;
  s.Initialize();
  // The cancellation arrives first, so that the outcome does not depend on timing.
  s.client.Notify("$/cancelRequest", {{"id", 77}});
  s.client.Send({{"jsonrpc", "2.0"}, {"id", 77}, {"method", "textDocument/formatting"},
                 {"params", {{"textDocument", {{"uri", Uri(kScrewing)}}}}}});
  const std::optional<Json> response = s.client.Response(77);
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ((*response)["error"]["code"], -32800);
  EXPECT_EQ(s.Shutdown(), 0);
}

TEST(LspStdio, AFileOutsideTheRootsIsCheckedOnItsOwn) {
  const fs::path dir = fs::temp_directory_path() / "lr-lsp-outside";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "Lonely.skill").generic_string();
  Session s;
  s.Initialize();
  s.Open(path, "skill Lonely {\n  outcomes done;\n  Nothing n;\n  start -> n;\n}\n");
  const std::optional<Json> diagnostics =
      s.Diagnostics(path, [](const Json& d) { return HasCode(d, "LR101"); });
  EXPECT_TRUE(diagnostics.has_value());
  EXPECT_EQ(s.Shutdown(), 0);
}

TEST(LspStdio, EditsWhileCheckingAndA50MegabyteBufferNeverBlockTheServer) {
  Session s;
  s.Initialize();
  const std::string text = Read(kScrewing);
  s.Open(kScrewing, text);
  // 50 MB of comment lines: the check of it runs on the checker's thread.
  const std::string big_path = kRoot + "/models/assembly/screwing/Huge.skill";
  std::string big(50u << 20, ' ');
  for (std::size_t i = 0; i + 3 < big.size(); i += 100) { big[i] = '/'; big[i + 1] = '/'; big[i + 99] = '\n'; }
  s.Open(big_path, big);
  // Twenty edits in a row, the last one wrong.
  for (int v = 2; v <= 20; ++v) s.ChangeAll(kScrewing, text + std::string(static_cast<std::size_t>(v), '\n'), v);
  std::string broken = text;
  broken.replace(broken.find("= 2 Nm;"), 7, "= 2 Nmm;");
  s.ChangeAll(kScrewing, broken, 21);
  // The server answers at once, whatever the checker is doing.
  const auto before = std::chrono::steady_clock::now();
  const int id = s.client.Request("textDocument/codeAction",
                                  {{"textDocument", {{"uri", Uri(kScrewing)}}},
                                   {"range", {{"start", {{"line", 0}, {"character", 0}}},
                                              {"end", {{"line", 0}, {"character", 0}}}}},
                                   {"context", {{"diagnostics", Json::array()}}}});
  ASSERT_TRUE(s.client.Response(id, std::chrono::seconds(5)).has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - before, std::chrono::seconds(5));
  // The diagnostics that finally come are those of the last text, with its version.
  const std::optional<Json> message = s.client.WaitFor([&](const Json& m) {
    return m.value("method", "") == "textDocument/publishDiagnostics" &&
           m["params"]["uri"] == Uri(kScrewing) && m["params"].value("version", 0) == 21;
  }, std::chrono::seconds(60));
  ASSERT_TRUE(message.has_value());
  EXPECT_TRUE(HasCode((*message)["params"]["diagnostics"], "LR004"));
  s.client.Notify("textDocument/didClose", {{"textDocument", {{"uri", Uri(big_path)}}}});
  EXPECT_EQ(s.Shutdown(), 0);
}

TEST(LspStdio, VerifyThisProcessAnswersAndPublishesTheKinematicFindings) {
  const std::string sweep = kRoot + "/models/examples/faulty/motions/Sweep.skill";
  Session s;
  s.Initialize({{"workcell", "models/examples/faulty/cells/FaultyCell.workcell"}});
  s.Open(sweep, Read(sweep));
  ASSERT_TRUE(s.Diagnostics(sweep, [](const Json&) { return true; }).has_value());
  const int id = s.client.Request("workspace/executeCommand",
                                  {{"command", "lightrocks.verify"}, {"arguments", Json::array({Uri(sweep)})}});
  // The editor sees the findings where the file is open, beside the check's (published just
  // before the answer).
  EXPECT_TRUE(s.Diagnostics(sweep, [](const Json& d) { return HasCode(d, "LR603") && HasCode(d, "LR601"); })
                  .has_value());
  const std::optional<Json> response = s.client.Response(id, std::chrono::seconds(120));
  ASSERT_TRUE(response.has_value());
  const Json& result = (*response)["result"];
  ASSERT_TRUE(result.contains("summary")) << response->dump();
  std::set<std::string> codes;
  for (const Json& finding : result["findings"]) {
    if (finding.value("uri", "") == Uri(sweep)) codes.insert(finding["code"].get<std::string>());
  }
  for (const char* code : {"LR601", "LR602", "LR603", "LR605", "LR607", "LR608"}) {
    EXPECT_EQ(codes.count(code), 1u) << code << " in " << result.dump();
  }
  // An edit of the file takes its kinematic findings away: they pointed into the old text.
  s.ChangeAll(sweep, Read(sweep) + "\n", 2);
  EXPECT_TRUE(s.Diagnostics(sweep, [](const Json& d) { return !HasCode(d, "LR603"); }).has_value());
  EXPECT_EQ(s.Shutdown(), 0);
}

}  // namespace
}  // namespace lr::test
