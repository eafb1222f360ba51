#include "tests/fuzz/fuzz_models.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "analysis/net_analysis.h"
#include "analysis/probability.h"
#include "analysis/resolve.h"
#include "analysis/statechart.h"
#include "frontend/loader.h"
#include "frontend/symbol_table.h"
#include "tests/fuzz/fuzz_invariants.h"

namespace lr::fuzz {
namespace {

// What each input is checked beside: the robot API and the domain types every layer names, an
// action, a skill that runs it at a taught pose. Each layer of input has something to resolve
// against (a workcell's poses meet `@home`), and an input declaring one of these models stands
// in for it. Every file here is parsed and resolved again with each input, so the library is
// kept to what that needs: each further file costs about a sixth of the rate (docs/fuzzing.md).
constexpr const char* kInputLibrary[] = {
    "domain/Assembly.cd",
    "lbr/LBR.cd",
    "assembly/common/MoveTo.action",
    "assembly/common/MoveHome.skill",
};
constexpr std::string_view kInputLibraryNet = "assembly.common.MoveHome";

// The screwing case study with every model it uses, checked once per process for the targets
// whose input is no model (the outcome statistics name its instance paths).
constexpr const char* kAnalysisLibrary[] = {
    "domain/Assembly.cd",
    "lbr/LBR.cd",
    "assembly/common/GraspPart.action",
    "assembly/common/MoveLinear.action",
    "assembly/common/MoveTo.action",
    "assembly/common/PickPart.skill",
    "assembly/common/PushUntilContact.action",
    "assembly/common/Retreat.skill",
    "assembly/screwing/CloseGripper.action",
    "assembly/screwing/GraspAndScrew.task",
    "assembly/screwing/OpenGripper.action",
    "assembly/screwing/PlaceOverThread.skill",
    "assembly/screwing/RotateBack.action",
    "assembly/screwing/ScrewAssembly.process",
    "assembly/screwing/Screwing.skill",
    "assembly/screwing/Spin.action",
    "cells/ScrewCell.workcell",
};
constexpr std::string_view kAnalysisProcess = "assembly.screwing.ScrewAssembly";
constexpr std::string_view kAnalysisRoot = "/lightrocks-fuzz/screwing";

struct Library {
  SourceOverlays overlays;
  std::map<std::string, std::string> shipped;  // overlay key -> the shipped text
};

// The shipped files of `files` as overlays under `root`, read once.
template <std::size_t N>
Library ReadLibrary(const char* const (&files)[N], std::string_view root) {
  Library l;
  for (const char* file : files) {
    const std::string source = std::string(LR_SOURCE_DIR) + "/models/" + file;
    std::ifstream in(source, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "fuzz: cannot read the library file %s\n", source.c_str());
      std::abort();
    }
    std::stringstream text;
    text << in.rdbuf();
    const std::string path = std::string(root) + "/" + file;
    l.overlays.Set(path, text.str());
    l.shipped.emplace(SourceOverlays::Key(path), text.str());
  }
  return l;
}

// Read once per process, on the first input.
Library& TheLibrary() {
  static Library library = ReadLibrary(kInputLibrary, kLibraryRoot);
  return library;
}

bool IdentifierStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool IdentifierChar(char c) { return IdentifierStart(c) || (c >= '0' && c <= '9'); }

// A name that makes a sane path part.
bool Usable(std::string_view name) {
  if (name.empty() || name.size() > 64 || !IdentifierStart(name[0])) return false;
  for (char c : name) {
    if (!IdentifierChar(c)) return false;
  }
  return true;
}

}  // namespace

std::string InputPath(ast::ModelKind kind, std::string_view text) {
  // Words of identifier characters and dots; the word after `package` is the package, the word
  // after the language's keyword the model's name. Comments and strings are not skipped: a
  // guess is enough, the loader reports a wrong one (LR005, LR006).
  const std::string_view keyword =
      kind == ast::ModelKind::kClassDiagram ? "classdiagram" : Spelling(kind);
  std::string_view package, name, previous;
  for (std::size_t i = 0; i < text.size() && (package.empty() || name.empty());) {
    if (!IdentifierChar(text[i])) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && (IdentifierChar(text[end]) || text[end] == '.')) ++end;
    const std::string_view word = text.substr(i, end - i);
    if (previous == "package" && package.empty()) package = word;
    if (previous == keyword && name.empty()) name = word;
    previous = word;
    i = end;
  }
  std::string folder;
  std::size_t parts = 0;
  for (std::string_view rest = package; !rest.empty();) {
    const std::size_t dot = rest.find('.');
    const std::string_view part = rest.substr(0, dot);
    if (!Usable(part) || ++parts > 8) {
      folder.clear();
      break;
    }
    folder += std::string(part) + "/";
    rest = dot == std::string_view::npos ? std::string_view() : rest.substr(dot + 1);
  }
  const std::string stem = Usable(name) ? std::string(name) : std::string("Fuzz");
  const std::string relative = folder + stem + std::string(FileExtension(kind));
  const std::string in_library = std::string(kLibraryRoot) + "/" + relative;
  if (TheLibrary().shipped.count(SourceOverlays::Key(in_library)) > 0) return in_library;
  return std::string(kInputRoot) + "/" + relative;
}

void CheckModel(ast::ModelKind kind, const std::uint8_t* data, std::size_t size) {
  Library& library = TheLibrary();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string path = InputPath(kind, text);
  library.overlays.Set(path, std::string(text));

  DiagnosticSink sink;
  LoadOptions load;
  load.paths = {std::string(kLibraryRoot)};
  if (path.starts_with(kInputRoot)) load.paths.emplace_back(kInputRoot);
  load.overlays = &library.overlays;
  load.use_disk = false;
  // The library's files are parsed once; only the input is parsed per run.
  static ParseCache parsed;
  load.parse_cache = &parsed;
  const ModelSet models = LoadModels(load, sink);
  if (!models.io_problems.empty()) {
    std::fprintf(stderr, "fuzz: the in-memory library has an I/O problem: %s\n",
                 models.io_problems[0].message.c_str());
    std::abort();
  }
  const SymbolTable symbols = SymbolTable::Build(models, sink);
  const ModelSymbol* input = nullptr;
  std::map<std::string, Span> poses;
  ResolveOptions resolve;
  for (std::size_t i = 0; i < models.files.size(); ++i) {
    if (models.files[i].display_path != path) continue;
    input = symbols.ModelOfFile(i);
    // A workcell input is the `--workcell`: its taught poses are checked against the library.
    if (const auto* cell = std::get_if<ast::Workcell>(&models.files[i].ast->model)) {
      poses = TaughtPoses(*cell);
      resolve.poses = &poses;
    }
  }
  const Program program = Resolve(models, symbols, resolve, sink);
  AnalyzeNets(program, sink);

  // `lightrocks analyze` runs whatever the check found; the statechart needs a clean program.
  // The input's net, else the library's when the input stands in for a model it uses (else the
  // library's net would come out the same as without the input).
  const auto is_net = [](const ModelSymbol* m) {
    return m != nullptr && (m->kind == ast::ModelKind::kSkill || m->kind == ast::ModelKind::kTask ||
                            m->kind == ast::ModelKind::kProcess);
  };
  const auto shipped = library.shipped.find(SourceOverlays::Key(path));
  const bool replaces = shipped != library.shipped.end();
  const ModelSymbol* root =
      is_net(input) ? input : replaces ? symbols.FindModel(kInputLibraryNet) : nullptr;
  if (is_net(root)) {
    ProbabilityAnalysis analysis(program, sink, ProbabilityOptions{});
    analysis.Analyze(*root);
    if (sink.ErrorCount() == 0) BuildStatechart(program, *root);
  }
  CheckSpans(sink.diagnostics(), models.sources);

  // Back to the shipped library for the next input.
  if (replaces) {
    library.overlays.Set(path, shipped->second);
  } else {
    library.overlays.Erase(path);
  }
}

const CheckedLibrary& TheCheckedLibrary() {
  static const CheckedLibrary* const checked = [] {
    auto* c = new CheckedLibrary;  // never destroyed: fuzz targets end with exit()
    static const Library library = ReadLibrary(kAnalysisLibrary, kAnalysisRoot);
    DiagnosticSink sink;
    LoadOptions load;
    load.paths = {std::string(kAnalysisRoot)};
    load.overlays = &library.overlays;
    load.use_disk = false;
    c->models = LoadModels(load, sink);
    c->symbols = std::make_unique<SymbolTable>(SymbolTable::Build(c->models, sink));
    c->program = std::make_unique<Program>(Resolve(c->models, *c->symbols, {}, sink));
    c->process = c->symbols->FindModel(kAnalysisProcess);
    if (c->process == nullptr || sink.ErrorCount() > 0) {
      for (const Diagnostic& d : sink.diagnostics()) std::fprintf(stderr, "%s\n", d.message.c_str());
      std::fprintf(stderr, "fuzz: the shipped screwing library does not check cleanly\n");
      std::abort();
    }
    return c;
  }();
  return *checked;
}

}  // namespace lr::fuzz
