// `lightrocks generate --target NAME -o DIR MODEL…`: the requested models checked, then the
// target's files written under DIR. `--target all` writes every target, each under DIR/NAME,
// several at once. Nothing is written when the models have errors.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <ostream>

#include "cli/commands.h"
#include "codegen/generator.h"

namespace lr {

int RunGenerateCommand(const GenerateCommandOptions& options, std::ostream& out, std::ostream& err) {
  namespace fs = std::filesystem;
  if (options.list) {
    for (const Generator* generator : Generators()) {
      out << generator->name() << "\t" << generator->description() << "\n";
    }
    return 0;
  }
  const bool all = options.target == "all";
  std::vector<const Generator*> targets;
  if (all) {
    targets = Generators();
  } else if (const Generator* generator = FindGenerator(options.target)) {
    targets.push_back(generator);
  } else {
    err << "lightrocks: error: no target `" << options.target << "` (`lightrocks generate --list`, or `all`)\n";
    return 2;
  }
  if (options.output.empty()) {
    err << "lightrocks: error: `generate` needs `-o DIR`\n";
    return 2;
  }
  std::unique_ptr<CheckRun> run = RunCheck(options.check.check);
  for (const IoProblem& problem : run->io_problems) {
    err << "lightrocks: " << (problem.fatal ? "error: " : "warning: ") << problem.message << "\n";
  }
  if (run->has_fatal_io_problem()) return 2;
  if (run->error_count() > 0) {
    // The findings say why; a half-correct program is not generated.
    return EmitRun(*run, options.check, "", out, err);
  }
  std::vector<const ModelSymbol*> models;
  for (const ModelSymbol& model : run->symbols->models()) {
    if (run->models.files[model.file_index].requested) models.push_back(&model);
  }
  std::sort(models.begin(), models.end(), [](const ModelSymbol* a, const ModelSymbol* b) {
    return a->qualified_name < b->qualified_name;
  });
  // Each target writes its own files (under DIR/NAME for `all`) on the thread that made them.
  std::vector<std::size_t> written(targets.size(), 0);
  std::vector<std::string> failed(targets.size());
  RunGenerators(*run->program, models, targets, [&](std::size_t t, std::vector<GeneratedFile> files) {
    const fs::path folder = all ? fs::path(options.output) / std::string(targets[t]->name()) : fs::path(options.output);
    for (const GeneratedFile& file : files) {
      const fs::path path = folder / file.path;
      std::error_code ec;
      fs::create_directories(path.parent_path(), ec);
      std::ofstream stream(path, std::ios::binary | std::ios::trunc);
      stream << file.text;
      if (!stream) {
        failed[t] = path.string();
        return;
      }
      ++written[t];
    }
  });
  for (std::size_t t = 0; t < targets.size(); ++t) {
    if (!failed[t].empty()) {
      err << "lightrocks: error: cannot write `" << failed[t] << "`\n";
      return 2;
    }
  }
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const std::string folder = all ? (fs::path(options.output) / std::string(targets[t]->name())).string() : options.output;
    out << "generated " << written[t] << " " << targets[t]->name() << " file" << (written[t] == 1 ? "" : "s")
        << " in " << folder << "\n";
  }
  return 0;
}

}  // namespace lr
