// Through the server: an edit of an open document is re-checked incrementally and publishes what
// a whole check finds; opening and closing documents check the whole workspace.
#include <gtest/gtest.h>

#include <string>

#include "tests/lsp/lsp_test_client.h"

namespace lr::lsp {
namespace {

const std::string kRoot = LR_SOURCE_DIR;

bool IsCheckOfGeneration(const Json& params) { return params.value("current", false); }

TEST(RecheckThroughTheServer, AnEditIsRecheckedIncrementallyAndOpeningIsWhole) {
  testing::LspTestClient client;
  client.Initialize(kRoot);
  ASSERT_TRUE(client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration));
  const std::string path = kRoot + "/models/assembly/screwing/Screwing.skill";
  const std::string uri = UriFromPath(path);
  const std::string text = testing::ReadText(path);
  client.Notify("textDocument/didOpen",
                {{"textDocument", {{"uri", uri}, {"languageId", "lightrocks"}, {"version", 1}, {"text", text}}}});
  std::optional<Json> opened = client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration);
  ASSERT_TRUE(opened);
  EXPECT_FALSE((*opened)["params"]["incremental"].get<bool>());

  // A transition from a node that does not exist: an error in this file, found by a re-check
  // of the skill and the nets above it only.
  std::string broken = text;
  broken.insert(broken.rfind('}'), "  nowhere:done -> fixed;\n");
  client.Notify("textDocument/didChange", {{"textDocument", {{"uri", uri}, {"version", 2}}},
                                           {"contentChanges", Json::array({{{"text", broken}}})}});
  std::optional<Json> edited = client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration);
  ASSERT_TRUE(edited);
  EXPECT_TRUE((*edited)["params"]["incremental"].get<bool>());
  EXPECT_GT((*edited)["params"]["modelsChecked"].get<int>(), 0);
  EXPECT_LT((*edited)["params"]["modelsChecked"].get<int>(), 20);
  std::optional<Json> published = client.AwaitNotification("textDocument/publishDiagnostics", [&](const Json& p) {
    if (p.value("uri", "") != uri) return false;
    for (const Json& d : p["diagnostics"]) {
      if (d.value("message", "").find("nowhere") != std::string::npos) return true;
    }
    return false;
  });
  ASSERT_TRUE(published) << "the unknown node was not reported";

  // Undone: the finding is gone again, still incrementally.
  client.Notify("textDocument/didChange", {{"textDocument", {{"uri", uri}, {"version", 3}}},
                                           {"contentChanges", Json::array({{{"text", text}}})}});
  std::optional<Json> undone = client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration);
  ASSERT_TRUE(undone);
  EXPECT_TRUE((*undone)["params"]["incremental"].get<bool>());
  std::optional<Json> cleared = client.AwaitNotification("textDocument/publishDiagnostics", [&](const Json& p) {
    if (p.value("uri", "") != uri) return false;
    for (const Json& d : p["diagnostics"]) {
      if (d.value("message", "").find("nowhere") != std::string::npos) return false;
    }
    return true;
  });
  EXPECT_TRUE(cleared);

  client.Notify("textDocument/didClose", {{"textDocument", {{"uri", uri}}}});
  std::optional<Json> closed = client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration);
  ASSERT_TRUE(closed);
  EXPECT_FALSE((*closed)["params"]["incremental"].get<bool>());
}

// A check re-sends only the lists that changed, besides those of open documents: a library of
// thousands of files with notes would otherwise cost each keystroke thousands of notifications.
TEST(RecheckThroughTheServer, UnchangedListsOfClosedFilesAreNotSentAgain) {
  testing::LspTestClient client;
  client.Initialize(kRoot);
  ASSERT_TRUE(client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration));
  // A closed file with a note (LR409), published after the first check.
  const std::string noted = UriFromPath(kRoot + "/models/nxt/cleanup/CollectBlueObjects.process");
  const auto of_noted = [&](const Json& p) { return p.value("uri", "") == noted; };
  const std::optional<Json> first = client.AwaitNotification("textDocument/publishDiagnostics", of_noted);
  ASSERT_TRUE(first);
  ASSERT_FALSE((*first)["params"]["diagnostics"].empty());

  const std::string path = kRoot + "/models/assembly/screwing/Screwing.skill";
  const std::string uri = UriFromPath(path);
  const std::string text = testing::ReadText(path);
  client.Notify("textDocument/didOpen",
                {{"textDocument", {{"uri", uri}, {"languageId", "lightrocks"}, {"version", 1}, {"text", text}}}});
  ASSERT_TRUE(client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration));
  client.Notify("textDocument/didChange", {{"textDocument", {{"uri", uri}, {"version", 2}}},
                                           {"contentChanges", Json::array({{{"text", text + "\n"}}})}});
  ASSERT_TRUE(client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration));
  // The open document got its list with each check; the closed file's list did not change.
  const auto of_open = [&](int version) {
    return [&uri, version](const Json& p) { return p.value("uri", "") == uri && p.value("version", 0) == version; };
  };
  EXPECT_TRUE(client.AwaitNotification("textDocument/publishDiagnostics", of_open(1), std::chrono::milliseconds(0)));
  EXPECT_TRUE(client.AwaitNotification("textDocument/publishDiagnostics", of_open(2), std::chrono::milliseconds(0)));
  EXPECT_FALSE(client.AwaitNotification("textDocument/publishDiagnostics", of_noted, std::chrono::milliseconds(0)));
}

// A client that watches files reports changes on disk: opening and closing a document then
// re-check incrementally too.
TEST(RecheckThroughTheServer, OpeningAndClosingAreIncrementalWhenTheClientWatchesFiles) {
  testing::LspTestClient client;
  client.Initialize(kRoot, Json::object(), /*watch_files=*/true);
  ASSERT_TRUE(client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration));
  const std::string path = kRoot + "/models/assembly/screwing/Screwing.skill";
  const std::string uri = UriFromPath(path);
  std::string broken = testing::ReadText(path);
  broken.insert(broken.rfind('}'), "  nowhere:done -> fixed;\n");
  client.Notify("textDocument/didOpen",
                {{"textDocument", {{"uri", uri}, {"languageId", "lightrocks"}, {"version", 1}, {"text", broken}}}});
  std::optional<Json> opened = client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration);
  ASSERT_TRUE(opened);
  EXPECT_TRUE((*opened)["params"]["incremental"].get<bool>());
  EXPECT_TRUE(client.AwaitNotification("textDocument/publishDiagnostics", [&](const Json& p) {
    return p.value("uri", "") == uri && p["diagnostics"].dump().find("nowhere") != std::string::npos;
  }));
  client.Notify("textDocument/didClose", {{"textDocument", {{"uri", uri}}}});
  std::optional<Json> closed = client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration);
  ASSERT_TRUE(closed);
  EXPECT_TRUE((*closed)["params"]["incremental"].get<bool>());
  // Closed, the file is what the disk holds again: its finding is gone.
  EXPECT_TRUE(client.AwaitNotification("textDocument/publishDiagnostics", [&](const Json& p) {
    return p.value("uri", "") == uri && p["diagnostics"].dump().find("nowhere") == std::string::npos;
  }));
}

// Only the re-checked files' findings are turned into messages after an edit: another open
// document keeps its list, sent again whole, and a closed file with notes keeps its own.
TEST(RecheckThroughTheServer, AnEditLeavesTheListsOfOtherFilesAsTheyWere) {
  testing::LspTestClient client;
  client.Initialize(kRoot, Json::object(), /*watch_files=*/true);
  ASSERT_TRUE(client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration));
  const auto open = [&](const std::string& relative, const std::string& marker) {
    const std::string path = kRoot + relative;
    std::string text = testing::ReadText(path);
    text.insert(text.rfind('}'), "  " + marker + ":done -> fixed;\n");
    client.Notify("textDocument/didOpen", {{"textDocument",
                                            {{"uri", UriFromPath(path)}, {"languageId", "lightrocks"}, {"version", 1}, {"text", text}}}});
    EXPECT_TRUE(client.AwaitNotification("lightrocks/checkFinished", IsCheckOfGeneration));
    return std::pair{UriFromPath(path), text};
  };
  const auto [screwing, screwing_text] = open("/models/assembly/screwing/Screwing.skill", "nowhere");
  const auto [retreat, retreat_text] = open("/models/assembly/common/Retreat.skill", "elsewhere");
  const auto has = [](const Json& p, const std::string& uri, const std::string& marker) {
    return p.value("uri", "") == uri && p["diagnostics"].dump().find(marker) != std::string::npos;
  };
  client.Notify("textDocument/didChange", {{"textDocument", {{"uri", screwing}, {"version", 2}}},
                                           {"contentChanges", Json::array({{{"text", screwing_text + "\n"}}})}});
  std::optional<Json> edited = client.AwaitNotification("lightrocks/checkFinished", [](const Json& p) {
    return IsCheckOfGeneration(p) && p.value("incremental", false);
  });
  ASSERT_TRUE(edited);
  // The last list each file got says what the editor shows.
  std::optional<Json> last_retreat, last_noted;
  const std::string noted = UriFromPath(kRoot + "/models/nxt/cleanup/CollectBlueObjects.process");
  while (std::optional<Json> p = client.AwaitNotification("textDocument/publishDiagnostics", [&](const Json& p) {
           return p.value("uri", "") == retreat || p.value("uri", "") == noted;
         }, std::chrono::milliseconds(0))) {
    ((*p)["params"]["uri"] == retreat ? last_retreat : last_noted) = (*p)["params"];
  }
  ASSERT_TRUE(last_retreat);
  EXPECT_TRUE(has(*last_retreat, retreat, "elsewhere")) << last_retreat->dump();
  ASSERT_TRUE(last_noted);
  EXPECT_FALSE((*last_noted)["diagnostics"].empty());
}

}  // namespace
}  // namespace lr::lsp
