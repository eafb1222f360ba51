// Recheck (pipeline/check.h) against RunCheck: after any edit, and after any series of edits,
// the incremental re-check gives byte for byte the findings of a whole check of the same texts.
// The edits are the seeded mutations of the mutation test on the shipped models (all of them in
// memory: nothing is written), applied one at a time, chained, and undone.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "pipeline/check.h"
#include "tests/analysis/mutants.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

// Every field of every finding, with its file's path and the positions of its spans.
std::string Render(const CheckRun& run) {
  std::ostringstream out;
  auto span = [&](const Span& s) {
    if (!s.valid()) return std::string("-");
    const SourceFile& file = run.models.sources.file(s.file);
    const LineCol at = file.Locate(s.begin);
    return file.path() + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) + "+" +
           std::to_string(s.end - s.begin);
  };
  for (const Diagnostic& d : run.diagnostics) {
    out << Info(d.code).name << ' ' << static_cast<int>(d.severity) << ' ' << span(d.span) << ' '
        << d.message << '\n';
    for (const DiagnosticNote& note : d.notes) out << "  note " << span(note.span) << ' ' << note.message << '\n';
    if (d.help) out << "  help " << *d.help << '\n';
    if (d.fix) {
      out << "  fix " << d.fix->title << ' ' << span(d.fix->span) << " `" << d.fix->replacement << "`\n";
    }
    for (const WitnessStep& step : d.witness) out << "  step " << span(step.span) << ' ' << step.label << '\n';
  }
  for (const IoProblem& problem : run.io_problems) out << "io " << problem.message << '\n';
  return out.str();
}

struct Library {
  fs::path root = fs::path(LR_SOURCE_DIR) / "models";
  SourceOverlays overlays;
  ParseCache cache;

  CheckOptions Options(const std::string& workcell = {}) {
    CheckOptions options = CheckOptionsFor({root.string()}, {root.string()}, workcell);
    options.overlays = &overlays;
    options.parse_cache = &cache;
    return options;
  }
  std::string Path(const mutants::Mutant& mutant) const { return (root / mutant.file).string(); }
};

TEST(Recheck, EveryEditGivesTheFindingsOfAWholeCheck) {
  Library library;
  const std::string workcell = (library.root / "cells" / "ScrewCell.workcell").string();
  for (const std::string& cell : {std::string(), workcell}) {
    SCOPED_TRACE(cell.empty() ? "without a workcell" : "with --workcell");
    library.overlays = {};
    const CheckOptions options = library.Options(cell);
    const std::unique_ptr<CheckRun> base = RunCheck(options);
    const std::string base_text = Render(*base);
    ASSERT_TRUE(base->io_problems.empty()) << base_text;
    std::size_t incremental = 0, total = 0, redone = 0;
    for (const mutants::Mutant& mutant : mutants::MakeMutants(library.root, 12, 17)) {
      SCOPED_TRACE(mutant.file + " line " + std::to_string(mutant.line) + ": " +
                   mutants::KindName(mutant.kind));
      const std::string path = library.Path(mutant);
      const std::string original = mutants::ReadAll(path);
      library.overlays.Set(path, mutant.text);
      const std::unique_ptr<CheckRun> edited = Recheck(*base, {{path, mutant.text}}, options);
      const std::unique_ptr<CheckRun> whole = RunCheck(options);
      ASSERT_EQ(Render(*edited), Render(*whole));
      ++total;
      if (edited->incremental) {
        ++incremental;
        redone += edited->models_rechecked;
        EXPECT_LT(edited->models_rechecked, edited->symbols->models().size());
      }
      // Undone, from the edited run: the findings of the start again.
      library.overlays.Set(path, original);
      const std::unique_ptr<CheckRun> undone = Recheck(*edited, {{path, original}}, options);
      ASSERT_EQ(Render(*undone), base_text);
      library.overlays = {};
    }
    std::printf("%zu edits%s: %zu re-checked incrementally, %.1f models each on average (of %zu)\n",
                total, cell.empty() ? "" : " with a workcell", incremental,
                incremental ? static_cast<double>(redone) / static_cast<double>(incremental) : 0.0,
                base->symbols->models().size());
    // Most edits keep every declaration: they must not fall back to a whole check.
    EXPECT_GT(incremental, total / 2);
  }
}

TEST(Recheck, ASeriesOfEditsStaysExact) {
  Library library;
  const CheckOptions options = library.Options();
  std::unique_ptr<CheckRun> run = RunCheck(options);
  // Mutations of different files kept one after the other, each re-checked from the last.
  for (const mutants::Mutant& mutant : mutants::MakeMutants(library.root, 5, 23)) {
    SCOPED_TRACE(mutant.file + ": " + mutants::KindName(mutant.kind));
    const std::string path = library.Path(mutant);
    if (library.overlays.Find(path) != nullptr) continue;  // one mutation per file
    library.overlays.Set(path, mutant.text);
    run = Recheck(*run, {{path, mutant.text}}, options);
    ASSERT_EQ(Render(*run), Render(*RunCheck(options)));
  }
}

TEST(Recheck, FallsBackToAWholeCheckWhenDeclarationsChange) {
  Library library;
  const CheckOptions options = library.Options();
  const std::unique_ptr<CheckRun> base = RunCheck(options);
  const std::string path = (library.root / "assembly" / "screwing" / "Spin.action").string();
  std::string text = mutants::ReadAll(path);
  ASSERT_NE(text.find("action Spin"), std::string::npos);
  // A model known by its file's name keeps its name when the declaration says another (LR005),
  // so what changes the declarations is its kind.
  text.replace(text.find("action Spin"), 11, "skill Spin");
  library.overlays.Set(path, text);
  const std::unique_ptr<CheckRun> changed = Recheck(*base, {{path, text}}, options);
  EXPECT_FALSE(changed->incremental);
  EXPECT_EQ(Render(*changed), Render(*RunCheck(options)));
}

TEST(Recheck, AnEditRechecksTheEditedModelAndWhatUsesIt) {
  Library library;
  const CheckOptions options = library.Options();
  const std::unique_ptr<CheckRun> base = RunCheck(options);
  const std::string path = (library.root / "assembly" / "screwing" / "Spin.action").string();
  std::string text = mutants::ReadAll(path);
  text += "\n// a comment at the end\n";
  const std::unique_ptr<CheckRun> edited = Recheck(*base, {{path, text}}, options);
  ASSERT_TRUE(edited->incremental);
  // Spin, the skills that use it, the tasks above them and the processes above those — not the
  // class diagrams, the other actions or the unrelated case studies.
  const ModelSymbol* spin = edited->symbols->FindModel("assembly.screwing.Spin");
  ASSERT_NE(spin, nullptr);
  std::size_t users = 0;
  for (const auto& uses : base->program->uses()) {
    users += std::count(uses.begin(), uses.end(),
                        static_cast<std::uint32_t>(spin - edited->symbols->models().data()));
  }
  EXPECT_GE(edited->models_rechecked, 1 + users);
  EXPECT_LT(edited->models_rechecked, edited->symbols->models().size() / 2);
  EXPECT_EQ(Render(*edited), Render(*base));
}

TEST(Recheck, ATextEqualToTheCheckedOneIsNoChange) {
  Library library;
  const CheckOptions options = library.Options();
  const std::unique_ptr<CheckRun> base = RunCheck(options);
  const std::string path = (library.root / "assembly" / "screwing" / "Spin.action").string();
  const std::unique_ptr<CheckRun> same = Recheck(*base, {{path, mutants::ReadAll(path)}}, options);
  EXPECT_TRUE(same->incremental);
  EXPECT_EQ(same->models_rechecked, 0u);
  EXPECT_EQ(Render(*same), Render(*base));
}

TEST(Recheck, AFileThatWasNotLoadedIsAWholeCheck) {
  Library library;
  const CheckOptions options = library.Options();
  const std::unique_ptr<CheckRun> base = RunCheck(options);
  const std::string path = (library.root / "assembly" / "screwing" / "New.action").string();
  const std::string text = "package assembly.screwing;\naction New {\n  duration 1 s;\n}\n";
  library.overlays.Set(path, text);
  const std::unique_ptr<CheckRun> added = Recheck(*base, {{path, text}}, options);
  EXPECT_FALSE(added->incremental);
  EXPECT_NE(added->models.FindByPath(path), nullptr);
  EXPECT_EQ(Render(*added), Render(*RunCheck(options)));
}

}  // namespace
}  // namespace lr
