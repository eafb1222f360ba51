// lr_bench_lsp: `lightrocks lsp` on a synthetic library, driven over pipes as an editor drives
// it. Prints the initial check's time, the time from an edit of one skill to its diagnostics
// (100 edits, alternating a unit error and its fix), and the server's peak resident memory.
//
//   lr_bench_lsp LIGHTROCKS LIBRARY_DIR [EDITS]
//
// LIBRARY_DIR is written by lr_gen_library (bench/run_lsp_bench.sh does both).
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <tuple>

#include "../tests/lsp_stdio/stdio_client.h"
#include "edited_skill.h"

namespace fs = std::filesystem;
using lr::test::Json;
using lr::test::StdioClient;
using Clock = std::chrono::steady_clock;

namespace {

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

double Percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(p * static_cast<double>(values.size() - 1) + 0.5)];
}

// The server's peak resident set in MB, read from /proc while it runs.
double PeakMb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024;
  }
  return 0;
}

// The server: the one child of this process (the client does not expose its pid).
pid_t ServerPid() {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    std::ifstream stat(entry.path() / "stat");
    std::string pid, comm, state;
    pid_t ppid = 0;
    if (stat >> pid >> comm >> state >> ppid && ppid == getpid()) return std::stoi(pid);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: lr_bench_lsp LIGHTROCKS LIBRARY_DIR [EDITS]\n";
    return 2;
  }
  const std::string library = fs::absolute(argv[2]).lexically_normal().generic_string();
  const int edits = argc > 3 ? std::atoi(argv[3]) : 100;
  const std::optional<lr::bench::EditedSkill> skill = lr::bench::FindEditedSkill(library);
  if (!skill) {
    std::cerr << "no skill in " << library << "\n";
    return 2;
  }
  const std::string& skill_path = skill->path;
  const std::string& skill_text = skill->text;

  StdioClient client({argv[1], "lsp", "--debounce-ms", "0"});
  const auto start = Clock::now();
  // As VS Code and Neovim ≥ 0.9 do, the client watches files: opening a document then needs
  // no whole check to see what changed on disk.
  const Json capabilities = {{"workspace", {{"didChangeWatchedFiles", {{"dynamicRegistration", true}}}}}};
  const int init = client.Request("initialize", {{"rootUri", "file://" + library}, {"capabilities", capabilities}});
  if (!client.Response(init)) return 1;
  client.Notify("initialized", Json::object());
  const auto checked = [](const Json& m) { return m.value("method", "") == "lightrocks/checkFinished"; };
  std::optional<Json> first = client.WaitFor(checked, std::chrono::seconds(120));
  if (!first) {
    std::cerr << "no initial check\n";
    return 1;
  }
  const double initial_ms = Ms(Clock::now() - start);
  const std::size_t files = (*first)["params"]["files"];

  const std::string uri = "file://" + skill_path;
  client.Notify("textDocument/didOpen", {{"textDocument", {{"uri", uri}, {"languageId", "lightrocks-skill"},
                                                           {"version", 1}, {"text", skill_text}}}});
  client.WaitFor(checked, std::chrono::seconds(120));
  // The edit: a comment line at the top of the skill whose text changes with every edit. The
  // skill's models are re-checked each time (a comment moves every span after it).
  std::vector<double> latencies;
  std::vector<double> server_ms;  // the check alone, as the server times it
  std::vector<double> rechecked;  // models re-checked per edit
  int incremental = 0;
  for (int v = 2; v < edits + 2; ++v) {
    const std::string text = (v % 2 == 0 ? "// edit " + std::to_string(v) + "\n" : "// edit\n") + skill_text;
    const auto sent = Clock::now();
    client.Notify("textDocument/didChange", {{"textDocument", {{"uri", uri}, {"version", v}}},
                                             {"contentChanges", Json::array({{{"text", text}}})}});
    std::optional<Json> done = client.WaitFor([&](const Json& m) {
      return checked(m) && m["params"]["current"] == true;
    }, std::chrono::seconds(120));
    if (!done) {
      std::cerr << "no check after edit " << v << "\n";
      return 1;
    }
    latencies.push_back(Ms(Clock::now() - sent));
    server_ms.push_back((*done)["params"].value("milliseconds", 0.0));
    incremental += (*done)["params"].value("incremental", false) ? 1 : 0;
    rechecked.push_back((*done)["params"].value("modelsChecked", 0.0));
    client.seen.clear();
  }
  // Back to the text on disk, so that positions in it are the document's.
  client.Notify("textDocument/didChange", {{"textDocument", {{"uri", uri}, {"version", edits + 2}}},
                                           {"contentChanges", Json::array({{{"text", skill_text}}})}});
  client.WaitFor([&](const Json& m) { return checked(m) && m["params"]["current"] == true; },
                 std::chrono::seconds(120));
  // Hover on the first node's type and completion after the first `n0:`, each 100 times.
  const auto position_of = [&](std::size_t offset) {
    const std::size_t line_start = skill_text.rfind('\n', offset == 0 ? 0 : offset - 1);
    const std::size_t begin = line_start == std::string::npos ? 0 : line_start + 1;
    return Json{{"line", std::count(skill_text.begin(), skill_text.begin() + static_cast<long>(begin), '\n')},
                {"character", offset - begin}};
  };
  const std::size_t node = skill_text.find(" n0;");
  const std::size_t type = skill_text.rfind(' ', node - 1) + 1;
  const std::size_t after = skill_text.find("n0:") + 3;
  std::vector<double> hovers, completions;
  int answered = 0;  // answers with content: a hover text, completion items
  for (int i = 0; i < 100; ++i) {
    for (auto [method, offset, times] : {std::tuple{"textDocument/hover", type, &hovers},
                                         std::tuple{"textDocument/completion", after, &completions}}) {
      const auto sent = Clock::now();
      const int request = client.Request(method, {{"textDocument", {{"uri", uri}}}, {"position", position_of(offset)}});
      const std::optional<Json> response = client.Response(request);
      if (!response) return 1;
      const Json& result = (*response)["result"];
      answered += result.is_object() && (result.contains("contents") || !result.value("items", Json::array()).empty());
      times->push_back(Ms(Clock::now() - sent));
    }
    client.seen.clear();
  }
  const double peak = PeakMb(ServerPid());
  const int id = client.Request("shutdown", nullptr);
  client.Response(id);
  client.Notify("exit", nullptr);
  client.ExitStatus();

  std::printf("## lightrocks lsp on %zu files (%s)\n\n", files, library.c_str());
  std::printf("| measure | value | goal |\n|---|---:|---:|\n");
  std::printf("| initial load, initialize to first check finished | %.0f ms | 1500 ms |\n", initial_ms);
  std::printf("| edit of one skill to its check finished, median of %d | %.0f ms | |\n", edits,
              Percentile(latencies, 0.5));
  std::printf("| edit of one skill to its check finished, p95 | %.0f ms | 50 ms |\n",
              Percentile(latencies, 0.95));
  std::printf("| the check alone on the server (its `milliseconds`), median | %.0f ms | |\n",
              Percentile(server_ms, 0.5));
  std::printf("| the check alone on the server, p95 | %.0f ms | |\n", Percentile(server_ms, 0.95));
  std::printf("| edits re-checked incrementally | %d of %d | |\n", incremental, edits);
  std::printf("| models re-checked per edit, median | %.0f | |\n", Percentile(rechecked, 0.5));
  if (!hovers.empty()) {
    std::printf("| hover on a node type, p95 of 100 (the first builds the symbol index) | %.1f ms | 20 ms |\n",
                Percentile(hovers, 0.95));
    std::printf("| hover, first | %.1f ms | |\n", hovers.front());
    std::printf("| completion after `node:`, p95 of 100 | %.1f ms | 20 ms |\n", Percentile(completions, 0.95));
    std::printf("| hovers and completions that answered with content | %d of %zu | |\n", answered,
                hovers.size() + completions.size());
  }
  std::printf("| peak resident memory of the server | %.0f MB | 500 MB |\n", peak);
  return 0;
}
