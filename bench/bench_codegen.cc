// Code generation at scale (issue 7): the library in LIBRARY_DIR (an `lr_gen_library` output) is
// loaded and checked once, then every registered target generates all its models and writes
// them under OUT_DIR/<target>/. Prints one row per target and the total.
//   lr_bench_codegen LIBRARY_DIR OUT_DIR [TARGET…]   (default: every target)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/check.h"
#include "codegen/generator.h"

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc < 3) {
    std::fprintf(stderr, "usage: lr_bench_codegen LIBRARY_DIR OUT_DIR [TARGET...]\n");
    return 2;
  }
  const std::vector<std::string> only(argv + 3, argv + argc);
  const std::string library = argv[1];
  const fs::path out = argv[2];
  auto t = Clock::now();
  auto run = lr::RunCheck(lr::CheckOptionsFor({library}, {library}));
  const double t_check = Seconds(t);
  if (run->error_count() > 0) {
    std::fprintf(stderr, "%s: the library has errors\n", library.c_str());
    return 1;
  }
  std::vector<const lr::ModelSymbol*> models;
  for (const lr::ModelSymbol& model : run->symbols->models()) {
    if (run->models.files[model.file_index].requested) models.push_back(&model);
  }
  std::sort(models.begin(), models.end(),
            [](const auto* a, const auto* b) { return a->qualified_name < b->qualified_name; });
  std::printf("%zu models, load + check %.2f s\n\n| target | files | output | generate | write | total |\n"
              "|---|---:|---:|---:|---:|---:|\n", models.size(), t_check);
  double all = 0;
  fs::remove_all(out / "one");
  for (const lr::Generator* generator : lr::Generators()) {
    if (!only.empty() && std::find(only.begin(), only.end(), generator->name()) == only.end()) continue;
    t = Clock::now();
    const std::vector<lr::GeneratedFile> files = generator->Generate(*run->program, models);
    const double t_generate = Seconds(t);
    t = Clock::now();
    std::size_t bytes = 0;
    for (const lr::GeneratedFile& file : files) {
      const fs::path path = out / "one" / std::string(generator->name()) / file.path;
      fs::create_directories(path.parent_path());
      std::ofstream(path, std::ios::binary | std::ios::trunc) << file.text;
      bytes += file.text.size();
    }
    const double t_write = Seconds(t);
    all += t_generate + t_write;
    std::printf("| %s | %zu | %.1f MB | %.2f s | %.2f s | %.2f s |\n", std::string(generator->name()).c_str(),
                files.size(), static_cast<double>(bytes) / 1e6, t_generate, t_write, t_generate + t_write);
  }
  std::printf("| all, one after the other | | | | | %.2f s |\n", all);
  // As `lightrocks generate --target all` does it: the targets on every core, each writing its
  // own files as soon as it has them.
  std::vector<const lr::Generator*> targets;
  for (const lr::Generator* generator : lr::Generators()) {
    if (only.empty() || std::find(only.begin(), only.end(), generator->name()) != only.end()) targets.push_back(generator);
  }
  fs::remove_all(out / "all");
  t = Clock::now();
  lr::RunGenerators(*run->program, models, targets, [&](std::size_t k, std::vector<lr::GeneratedFile> files) {
    for (const lr::GeneratedFile& file : files) {
      const fs::path path = out / "all" / std::string(targets[k]->name()) / file.path;
      fs::create_directories(path.parent_path());
      std::ofstream(path, std::ios::binary | std::ios::trunc) << file.text;
    }
  });
  std::printf("| all, in parallel (%u cores) | | | | | %.2f s |\n", std::thread::hardware_concurrency(), Seconds(t));
  return 0;
}
