// `lightrocks generate --target NAME -o DIR MODEL…`: the requested models checked, then the
// target's files written under DIR. Nothing is written when the models have errors.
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
  const Generator* generator = FindGenerator(options.target);
  if (generator == nullptr) {
    err << "lightrocks: error: no target `" << options.target << "` (`lightrocks generate --list`)\n";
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
  std::size_t written = 0;
  for (const GeneratedFile& file : generator->Generate(*run->program, models)) {
    const fs::path path = fs::path(options.output) / file.path;
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    std::ofstream stream(path, std::ios::binary | std::ios::trunc);
    stream << file.text;
    if (!stream) {
      err << "lightrocks: error: cannot write `" << path.string() << "`\n";
      return 2;
    }
    ++written;
  }
  out << "generated " << written << " " << generator->name() << " file" << (written == 1 ? "" : "s")
      << " in " << options.output << "\n";
  return 0;
}

}  // namespace lr
