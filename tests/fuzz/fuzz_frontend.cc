// libFuzzer target for lexer + parser + loader + resolver: any bytes, as any kind of model file,
// next to the shipped robot API so that resolution has something to find.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "cli/driver.h"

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
  lr::CheckOptions options;
  options.paths = {dir.string()};
  auto run = lr::RunCheck(options);
  return 0;
}
