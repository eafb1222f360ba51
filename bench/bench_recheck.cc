// lr_bench_recheck: the editor's re-check in process, without the server around it. Checks a
// library whole, then edits one skill N times (a comment line at its top whose text changes, as
// lr_bench_lsp does over pipes) and re-checks each edit with Recheck. Prints the whole check's
// time, the median and p95 of the re-checks and of freeing the run each replaces: what the
// language server's latency is made of.
//   lr_bench_recheck LIBRARY [EDITS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/edited_skill.h"
#include "pipeline/check.h"

namespace fs = std::filesystem;

namespace {

double Ms(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

double Percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(p * static_cast<double>(values.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: lr_bench_recheck LIBRARY [EDITS]\n");
    return 2;
  }
  const std::string library = fs::absolute(argv[1]).lexically_normal().generic_string();
  const int edits = argc > 2 ? std::max(1, std::atoi(argv[2])) : 100;
  const std::optional<lr::bench::EditedSkill> skill = lr::bench::FindEditedSkill(library);
  if (!skill) {
    std::fprintf(stderr, "no skill in %s\n", library.c_str());
    return 2;
  }
  const std::string& skill_path = skill->path;
  const std::string& skill_text = skill->text;
  const lr::CheckOptions options = lr::CheckOptionsFor({library});
  auto started = std::chrono::steady_clock::now();
  std::unique_ptr<lr::CheckRun> run = lr::RunCheck(options);
  const double whole = Ms(std::chrono::steady_clock::now() - started);
  std::vector<double> latencies, frees;
  std::size_t incremental = 0, rechecked = 0;
  for (int v = 0; v < edits; ++v) {
    const std::string text = "// edit " + std::to_string(v) + "\n" + skill_text;
    started = std::chrono::steady_clock::now();
    std::unique_ptr<lr::CheckRun> next = lr::Recheck(*run, {{skill_path, text}}, options);
    latencies.push_back(Ms(std::chrono::steady_clock::now() - started));
    incremental += next->incremental ? 1 : 0;
    rechecked = next->models_rechecked;
    // What the editor's checker pays after each check: the replaced run freed.
    started = std::chrono::steady_clock::now();
    run = std::move(next);
    frees.push_back(Ms(std::chrono::steady_clock::now() - started));
  }
  std::printf("| measure | value |\n|---|---:|\n");
  std::printf("| models | %zu |\n", run->models.files.size());
  std::printf("| whole check | %.0f ms |\n", whole);
  std::printf("| re-check of one skill edit, median of %d | %.1f ms |\n", edits,
              Percentile(latencies, 0.5));
  std::printf("| re-check, p95 | %.1f ms |\n", Percentile(latencies, 0.95));
  std::printf("| freeing the replaced run, median | %.1f ms |\n", Percentile(frees, 0.5));
  std::printf("| freeing the replaced run, p95 | %.1f ms |\n", Percentile(frees, 0.95));
  std::printf("| incremental | %zu of %d |\n", incremental, edits);
  std::printf("| models re-checked per edit | %zu |\n", rechecked);
  return 0;
}
