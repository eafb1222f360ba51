// libFuzzer target for lexer + parser + loader + resolver: any bytes, as any kind of model file,
// next to the shipped robot API so that resolution has something to find.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "analysis/net_analysis.h"
#include "analysis/resolve.h"
#include "frontend/loader.h"
#include "frontend/symbol_table.h"

namespace {

const char* kExtensions[] = {".skill", ".action", ".task", ".process", ".cd", ".workcell"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const fs::path dir = fs::temp_directory_path() / ("lr-fuzz-" + std::to_string(getpid()));
  static const bool created = [] {
    fs::remove_all(dir);
    fs::create_directories(dir / "demo");
    std::ofstream(dir / "demo/Robot.cd")
        << "package demo;\n<<robot>> classdiagram Robot {\n  interface Arm {\n"
           "    <<ptp>> void moveTo(Pose target, Velocity speed);\n"
           "    <<sensor>> Torque torque();\n  }\n}\n";
    return true;
  }();
  (void)created;
  const std::string extension = kExtensions[size == 0 ? 0 : data[0] % 6];
  for (const char* other : kExtensions) fs::remove(dir / "demo" / (std::string("Fuzz") + other));
  {
    std::ofstream out(dir / "demo" / ("Fuzz" + extension), std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  // The check pipeline without the CLI: load, symbols, resolve, net analyses.
  lr::DiagnosticSink sink;
  lr::LoadOptions options;
  options.paths = {dir.string()};
  const lr::ModelSet models = lr::LoadModels(options, sink);
  const lr::SymbolTable symbols = lr::SymbolTable::Build(models, sink);
  const lr::Program program = lr::Resolve(models, symbols, {}, sink);
  lr::AnalyzeNets(program, sink);
  return 0;
}
