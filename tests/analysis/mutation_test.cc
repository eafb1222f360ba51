// One mistake, one finding: seeded single mutations of the shipped models (a `;`, `{` or `}`
// removed, an import removed, two letters of a name swapped, a unit swapped for one of another
// dimension), each checked with the whole library. Prints a table per kind of mutation: how often
// an error lands within two lines of the mistake (or, for a name or an import, a finding names
// it), how many errors one mistake costs, and how often another file gets an error. Fails only on
// a crash (the run dies) and when fewer than 95 % of the mutants are found.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "pipeline/check.h"
#include "tests/analysis/mutants.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
using namespace mutants;

void WriteAll(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

struct Outcome {
  std::vector<std::string> findings;  // rendered briefly, for LR_MUTATION_VERBOSE
  bool found = false;
  std::size_t errors = 0;        // errors of the whole run
  std::size_t errors_elsewhere = 0;
};

bool Names(const Diagnostic& d, const std::string& name) {
  if (name.empty()) return false;
  auto has = [&](const std::string& text) { return text.find(name) != std::string::npos; };
  if (has(d.message) || (d.help && has(*d.help))) return true;
  return std::any_of(d.notes.begin(), d.notes.end(),
                     [&](const DiagnosticNote& note) { return has(note.message); });
}

Outcome Evaluate(const fs::path& library, const Mutant& mutant) {
  const CheckOptions options = CheckOptionsFor({library.string()}, {library.string()});
  const std::unique_ptr<CheckRun> run = RunCheck(options);
  Outcome outcome;
  const std::string mutated = (library / mutant.file).lexically_normal().string();
  for (const Diagnostic& d : run->diagnostics) {
    const bool in_file =
        d.span.valid() &&
        fs::path(run->models.sources.file(d.span.file).path()).lexically_normal().string() ==
            mutated;
    if (d.severity == Severity::kError) {
      const LineCol at = d.span.valid() ? run->models.sources.file(d.span.file).Locate(d.span.begin)
                                        : LineCol{};
      outcome.findings.push_back(
          (d.span.valid() ? fs::path(run->models.sources.file(d.span.file).path()).filename().string()
                          : std::string("-")) +
          ":" + std::to_string(at.line) + " " + std::string(Info(d.code).name) + " " + d.message);
      ++outcome.errors;
      if (!in_file) ++outcome.errors_elsewhere;
    }
    if (in_file && d.severity == Severity::kError) {
      const std::uint32_t line =
          run->models.sources.file(d.span.file).Locate(d.span.begin).line;
      if (line + 2 >= mutant.line && line <= mutant.line + 2) outcome.found = true;
    }
    if ((mutant.kind == Kind::kName || mutant.kind == Kind::kImport) && Names(d, mutant.name)) {
      outcome.found = true;
    }
  }
  return outcome;
}

std::size_t Percentile(std::vector<std::size_t> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t rank = static_cast<std::size_t>(std::ceil(p * values.size()));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

TEST(Mutation, OneMistakeGivesOneFindingWhereItIs) {
  const fs::path source = fs::path(LR_SOURCE_DIR) / "models";
  const fs::path library = fs::temp_directory_path() / "lr-mutation-library";
  fs::remove_all(library);
  fs::copy(source, library, fs::copy_options::recursive);
  fs::remove_all(library / "examples" / "faulty");  // faulty on purpose
  {
    const CheckOptions options = CheckOptionsFor({library.string()}, {library.string()});
    ASSERT_EQ(RunCheck(options)->error_count(), 0u) << "the shipped library must be clean";
  }
  const std::size_t per_kind = 40;
  const std::vector<Mutant> mutants = MakeMutants(library, per_kind, 20261217);

  struct Row {
    std::size_t count = 0, found = 0, elsewhere = 0;
    std::vector<std::size_t> errors;
  };
  std::map<Kind, Row> rows;
  std::vector<std::size_t> all_errors;
  std::size_t found = 0;
  std::vector<std::string> missed;
  for (const Mutant& mutant : mutants) {
    const fs::path path = library / mutant.file;
    const std::string original = ReadAll(path);
    WriteAll(path, mutant.text);
    const Outcome outcome = Evaluate(library, mutant);
    WriteAll(path, original);
    if (std::getenv("LR_MUTATION_VERBOSE") != nullptr) {
      std::printf("%s at %s:%u (%zu errors)\n", KindName(mutant.kind), mutant.file.c_str(),
                  mutant.line, outcome.errors);
      for (const std::string& finding : outcome.findings) std::printf("    %s\n", finding.c_str());
    }
    Row& row = rows[mutant.kind];
    ++row.count;
    row.errors.push_back(outcome.errors);
    all_errors.push_back(outcome.errors);
    if (outcome.errors_elsewhere > 0) ++row.elsewhere;
    if (outcome.found) {
      ++row.found;
      ++found;
    } else {
      missed.push_back(std::string(KindName(mutant.kind)) + " at " + mutant.file + ":" +
                       std::to_string(mutant.line));
    }
  }

  std::printf("\n%-26s %7s %9s %10s %10s %10s %14s\n", "mutation", "mutants", "found",
              "errors p50", "errors p90", "errors max", "other file");
  std::size_t syntax = 0, syntax_elsewhere = 0;
  for (Kind kind : kKinds) {
    const Row& row = rows[kind];
    if (IsSyntax(kind)) {
      syntax += row.count;
      syntax_elsewhere += row.elsewhere;
    }
    std::printf("%-26s %7zu %8.0f%% %10zu %10zu %10zu %13.0f%%\n", KindName(kind), row.count,
                100.0 * row.found / std::max<std::size_t>(1, row.count),
                Percentile(row.errors, 0.5), Percentile(row.errors, 0.9),
                row.errors.empty() ? 0 : *std::max_element(row.errors.begin(), row.errors.end()),
                100.0 * row.elsewhere / std::max<std::size_t>(1, row.count));
  }
  const double found_share = static_cast<double>(found) / static_cast<double>(mutants.size());
  std::printf("%-26s %7zu %8.0f%% %10zu %10zu %10s %13.0f%%  (of syntax mutants)\n", "all",
              mutants.size(), 100 * found_share, Percentile(all_errors, 0.5),
              Percentile(all_errors, 0.9), "",
              100.0 * syntax_elsewhere / std::max<std::size_t>(1, syntax));
  for (const std::string& miss : missed) std::printf("  not found: %s\n", miss.c_str());
  fs::remove_all(library);
  EXPECT_GE(found_share, 0.95);
}

}  // namespace
}  // namespace lr
