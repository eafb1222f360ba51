// Generators: the registry, deterministic output, names that cannot break the output, and the
// SCXML accepted by Qt's SCXML compiler when it is installed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <pugixml.hpp>
#include <set>

#include "pipeline/check.h"
#include "codegen/generator.h"
#include "tests/missing_tool.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
const std::string kSource = LR_SOURCE_DIR;

std::vector<const ModelSymbol*> Requested(const CheckRun& run) {
  std::vector<const ModelSymbol*> models;
  for (const ModelSymbol& model : run.symbols->models()) {
    if (run.models.files[model.file_index].requested) models.push_back(&model);
  }
  return models;
}

TEST(Codegen, TargetsAreRegisteredByName) {
  std::vector<std::string> names;
  for (const Generator* generator : Generators()) names.emplace_back(generator->name());
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  for (const char* name : {"cpp", "dot", "java", "scxml"}) {
    ASSERT_NE(FindGenerator(name), nullptr) << name;
    EXPECT_FALSE(FindGenerator(name)->description().empty());
  }
  EXPECT_EQ(FindGenerator("cobol"), nullptr);
}

// Every state id is unique and every transition targets one; the document is well-formed.
void ExpectSoundScxml(const std::string& text, const std::string& what) {
  pugi::xml_document document;
  const pugi::xml_parse_result parsed = document.load_string(text.c_str());
  ASSERT_TRUE(parsed) << what << ": " << parsed.description();
  std::set<std::string> ids;
  std::vector<std::string> targets;
  std::function<void(const pugi::xml_node&)> walk = [&](const pugi::xml_node& node) {
    if (const auto id = node.attribute("id")) {
      EXPECT_TRUE(ids.insert(id.value()).second) << what << ": " << id.value();
    }
    if (const auto target = node.attribute("target")) targets.push_back(target.value());
    if (const auto initial = node.attribute("initial")) targets.push_back(initial.value());
    for (const pugi::xml_node& child : node.children()) walk(child);
  };
  walk(document.child("scxml"));
  for (const std::string& target : targets) EXPECT_TRUE(ids.contains(target)) << what << ": " << target;
}

TEST(Codegen, ShippedModelsGiveDeterministicSoundScxmlAndDot) {
  auto run = RunCheck(CheckOptionsFor({kSource + "/models/assembly", kSource + "/models/nxt"},
                                      {kSource + "/models"}));
  ASSERT_EQ(run->error_count(), 0u);
  const auto models = Requested(*run);
  for (const char* target : {"scxml", "dot"}) {
    const auto first = FindGenerator(target)->Generate(*run->program, models);
    const auto second = FindGenerator(target)->Generate(*run->program, models);
    ASSERT_EQ(first.size(), second.size());
    EXPECT_GE(first.size(), 20u) << target;
    for (std::size_t f = 0; f < first.size(); ++f) {
      EXPECT_EQ(first[f].path, second[f].path);
      EXPECT_EQ(first[f].text, second[f].text) << first[f].path;
      if (std::string(target) == "scxml") ExpectSoundScxml(first[f].text, first[f].path);
    }
  }
}

// Node names that are SCXML's own ids, clash once joined with their parents, or are C++ and
// Java keywords; a string with markup in it.
void WriteHostile(const fs::path& dir) {
  std::ofstream(dir / "h" / "Api.cd") << "package h;\n\n<<robot>> classdiagram Api {\n"
                                      << "  interface Dev {\n    void act(String text);\n  }\n}\n";
  std::ofstream(dir / "h" / "Say.action")
      << "package h;\n\naction Say {\n  parameters {\n    Dev dev;\n    String text = \"\";\n  }\n"
      << "  execution {\n    dev.act(text);\n  }\n  exit done: true;\n}\n";
  std::ofstream(dir / "h" / "scxml.skill")
      << "package h;\n\nskill scxml {\n  outcomes done, error;\n\n  Say class;\n  Say done_x;\n"
      << "  Say new;\n\n  start -> class (text = \"<script>alert('&')</script>\\\"\");\n"
      << "  class -> done_x;\n  done_x -> new;\n  new -> done;\n}\n";
  std::ofstream(dir / "h" / "Outer.task")
      << "package h;\n\ntask Outer {\n  outcomes done;\n\n  scxml class;\n  scxml class_done_x;\n\n"
      << "  start -> class;\n  class:done, class:error -> class_done_x;\n  class_done_x:done, "
         "class_done_x:error -> done;\n}\n";
}

TEST(Codegen, HostileNamesAreMangledAndEscaped) {
  const fs::path dir = fs::temp_directory_path() / "lr-codegen-hostile";
  fs::remove_all(dir);
  fs::create_directories(dir / "h");
  WriteHostile(dir);
  auto run = RunCheck(CheckOptionsFor({dir.string()}, {dir.string()}));
  for (const Diagnostic& d : run->diagnostics) {
    ASSERT_NE(d.severity, Severity::kError) << Info(d.code).name << " " << d.message;
  }
  const auto models = Requested(*run);
  for (const GeneratedFile& file : FindGenerator("scxml")->Generate(*run->program, models)) {
    ExpectSoundScxml(file.text, file.path);
    EXPECT_EQ(file.text.find("<script>"), std::string::npos);
  }
  for (const GeneratedFile& file : FindGenerator("dot")->Generate(*run->program, models)) {
    if (file.path != "h/scxml.dot") continue;
    // The string is inside a DOT string: its quote is escaped, nothing ends the label early.
    EXPECT_NE(file.text.find("text = \\\"<script>alert('&')</script>\\\\\\\"\\\""), std::string::npos)
        << file.text;
  }
  fs::remove_all(dir);
}

// Writes `files` under `dir`.
void Write(const fs::path& dir, const std::vector<GeneratedFile>& files) {
  for (const GeneratedFile& file : files) {
    fs::create_directories((dir / file.path).parent_path());
    std::ofstream(dir / file.path, std::ios::binary) << file.text;
  }
}

// A program that includes both generated headers and binds every interface to a robot API
// that answers nothing: every forwarder must be a complete, concrete class.
const char* const kBindEverything = R"(#include "lightrocks_models.h"
#include "lightrocks_robot_api.h"
struct Silent final : lightrocks::RobotApi {
  lightrocks::Value Call(std::string_view, std::string_view, const std::vector<lightrocks::Value>&) override { return {}; }
};
int main() {
  Silent api;
  lightrocks_robot_api::Forwarders forwarders(api);
  const lightrocks_models::Devices devices = forwarders.devices();
  static_cast<void>(devices);
  return 0;
}
)";

int Compile(const fs::path& dir, const std::string& main_text, std::string& log) {
  std::ofstream(dir / "main.cc") << main_text;
  const std::string command = "g++ -std=c++20 -Wall -Wextra -Werror -I '" + kSource + "/runtime' -I '" +
                              dir.string() + "' '" + (dir / "main.cc").string() + "' -o '" +
                              (dir / "run").string() + "' > '" + (dir / "log").string() + "' 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(dir / "log");
  log.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return status;
}

TEST(Codegen, CppOfEveryShippedModelCompilesWithoutWarnings) {
  auto run = RunCheck(CheckOptionsFor({kSource + "/models/assembly", kSource + "/models/nxt"},
                                      {kSource + "/models"}));
  const fs::path dir = fs::temp_directory_path() / "lr-codegen-cpp";
  fs::remove_all(dir);
  Write(dir, FindGenerator("cpp")->Generate(*run->program, Requested(*run)));
  std::string log;
  EXPECT_EQ(Compile(dir, kBindEverything, log), 0) << log;
  fs::remove_all(dir);
}

TEST(Codegen, GeneratedCppRunsTheKnuthYaoDie) {
  auto run = RunCheck(CheckOptionsFor({kSource + "/tests/analysis/models/prob"},
                                      {kSource + "/tests/analysis/models"}));
  const fs::path dir = fs::temp_directory_path() / "lr-codegen-die";
  fs::remove_all(dir);
  Write(dir, FindGenerator("cpp")->Generate(*run->program, Requested(*run)));
  // A coin that comes up as scripted; the tracer prints each finished instance.
  const std::string main_text = R"(#include <cstdio>
#include "lightrocks_models.h"
struct Scripted : lightrocks_models::prob::Toss::Coin {
  const char* script;
  void flip() override {}
  bool heads() override { return *script++ == 'h'; }
};
struct Print : lightrocks::Tracer {
  void Finished(const std::vector<std::string_view>& chain, std::string_view outcome) override {
    std::printf("%.*s:%.*s ", static_cast<int>(chain.back().size()), chain.back().data(),
                static_cast<int>(outcome.size()), outcome.data());
  }
};
int main(int argc, char** argv) {
  Scripted coin;
  coin.script = argc > 1 ? argv[1] : "";
  lightrocks_models::Devices devices;
  devices.prob_Toss_Coin = &coin;
  Print print;
  lightrocks::Engine engine(&print);
  const std::string_view face = engine.Run("Die", [&] { return lightrocks_models::prob::Die{}.Run(engine, devices); });
  std::printf("\n%.*s\n", static_cast<int>(face.size()), face.data());
}
)";
  std::string log;
  ASSERT_EQ(Compile(dir, main_text, log), 0) << log;
  // Each exit evaluates heads() once more when the first is false: `h` decides heads, `t` then
  // `t` decides tails. s0:heads, s1:tails (t t), s4:heads -> face two.
  const std::string command = "'" + (dir / "run").string() + "' httht > '" + (dir / "out").string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  std::ifstream in(dir / "out");
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(out, "s0:heads s1:tails s4:heads Die:two \ntwo\n");
  fs::remove_all(dir);
}

TEST(Codegen, HostileNamesCompileInCppAndJava) {
  const fs::path dir = fs::temp_directory_path() / "lr-codegen-hostile-compile";
  fs::remove_all(dir);
  fs::create_directories(dir / "h");
  WriteHostile(dir);
  auto run = RunCheck(CheckOptionsFor({dir.string()}, {dir.string()}));
  const fs::path cpp = dir / "cpp";
  Write(cpp, FindGenerator("cpp")->Generate(*run->program, Requested(*run)));
  std::string log;
  EXPECT_EQ(Compile(cpp, kBindEverything, log), 0) << log;
  if (std::system("javac -version > /dev/null 2>&1") == 0) {
    const auto files = FindGenerator("java")->Generate(*run->program, Requested(*run));
    Write(dir / "java", files);
    std::string sources;
    for (const GeneratedFile& file : files) sources += " '" + (dir / "java" / file.path).string() + "'";
    EXPECT_EQ(std::system(("javac -Xlint:all -Werror -d '" + (dir / "classes").string() + "'" + sources +
                           " > /dev/null 2>&1").c_str()),
              0);
  } else if (testing_util::MissingToolFails()) {
    ADD_FAILURE() << "javac is not installed under CI (CI=true; Debian default-jdk-headless)";
  }
  fs::remove_all(dir);
}

TEST(Codegen, CompactJavaOfTheNxtCaseStudyCompiles) {
  if (std::system("javac -version > /dev/null 2>&1") != 0) {
    LR_MISSING_TOOL() << "javac is not installed (Debian default-jdk-headless; .ci/run installs it)";
  }
  for (const char* folder : {"/models/nxt", "/models/assembly"}) {
    auto run = RunCheck(CheckOptionsFor({kSource + folder}, {kSource + "/models"}));
    const fs::path dir = fs::temp_directory_path() / "lr-codegen-java";
    fs::remove_all(dir);
    const auto files = FindGenerator("java")->Generate(*run->program, Requested(*run));
    Write(dir, files);
    std::string sources;
    for (const GeneratedFile& file : files) {
      sources += " '" + (dir / file.path).string() + "'";
      // Compact: no reflection, no collections.
      EXPECT_EQ(file.text.find("java.util"), std::string::npos) << file.path;
      EXPECT_EQ(file.text.find("reflect"), std::string::npos) << file.path;
    }
    const std::string command = "javac -Xlint:all -Werror -d '" + (dir / "classes").string() + "'" +
                                sources + " > '" + (dir / "log").string() + "' 2>&1";
    const int status = std::system(command.c_str());
    std::ifstream log(dir / "log");
    EXPECT_EQ(status, 0) << folder << ": " << std::string((std::istreambuf_iterator<char>(log)), {});
    fs::remove_all(dir);
  }
}

TEST(Codegen, QtScxmlCompilerAcceptsEveryShippedModel) {
  const char* qscxmlc = "/usr/lib/qt6/libexec/qscxmlc";
  if (!fs::exists(qscxmlc)) {
    LR_MISSING_TOOL() << "Qt's SCXML compiler is not installed (Debian libqt6scxml6-bin; .ci/run installs it)";
  }
  auto run = RunCheck(CheckOptionsFor({kSource + "/models/assembly", kSource + "/models/nxt"},
                                      {kSource + "/models"}));
  const fs::path dir = fs::temp_directory_path() / "lr-codegen-qscxmlc";
  fs::remove_all(dir);
  std::size_t accepted = 0;
  for (const GeneratedFile& file : FindGenerator("scxml")->Generate(*run->program, Requested(*run))) {
    const fs::path path = dir / file.path;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << file.text;
    const std::string command = std::string(qscxmlc) + " '" + path.string() + "' -o '" +
                                (dir / "out").string() + "' > '" + (dir / "log").string() + "' 2>&1";
    const int status = std::system(command.c_str());
    std::ifstream log(dir / "log");
    const std::string output((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_EQ(status, 0) << file.path << ": " << output;
    accepted += status == 0;
  }
  EXPECT_GE(accepted, 20u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lr
