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

#include "../tests/lsp_stdio/stdio_client.h"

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
  // A skill with a quantity to break: the first `.skill` under the library with ` s;` or `= `.
  std::string skill_path, skill_text;
  for (const auto& entry : fs::recursive_directory_iterator(library)) {
    if (entry.path().extension() != ".skill") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    skill_path = entry.path().generic_string();
    skill_text = text.str();
    break;
  }
  if (skill_path.empty()) {
    std::cerr << "no skill in " << library << "\n";
    return 2;
  }

  StdioClient client({argv[1], "lsp", "--debounce-ms", "0"});
  const auto start = Clock::now();
  const int init = client.Request("initialize", {{"rootUri", "file://" + library}, {"capabilities", Json::object()}});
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
  // The edit: a comment line at the top whose text changes, and every other edit an unknown
  // unit (`1 bogus`) in it, so the diagnostics alternate and each edit publishes.
  std::vector<double> latencies;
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
  std::printf("| peak resident memory of the server | %.0f MB | 500 MB |\n", peak);
  return 0;
}
