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
#include "frontend/lexer.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void WriteAll(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

enum class Kind { kSemicolon, kLeftBrace, kRightBrace, kImport, kName, kUnit };
constexpr Kind kKinds[] = {Kind::kSemicolon, Kind::kLeftBrace, Kind::kRightBrace,
                           Kind::kImport,    Kind::kName,      Kind::kUnit};

const char* KindName(Kind kind) {
  switch (kind) {
    case Kind::kSemicolon: return "remove `;`";
    case Kind::kLeftBrace: return "remove `{`";
    case Kind::kRightBrace: return "remove `}`";
    case Kind::kImport: return "remove an import";
    case Kind::kName: return "swap two letters";
    case Kind::kUnit: return "unit of another dimension";
  }
  return "";
}

bool IsSyntax(Kind kind) {
  return kind == Kind::kSemicolon || kind == Kind::kLeftBrace || kind == Kind::kRightBrace;
}

struct Mutant {
  Kind kind;
  std::string file;  // relative to the library
  std::string text;  // the mutated file
  std::uint32_t line = 0;
  std::string name;  // the old name or the import's package, which a finding may name
};

// Where a mutation can go in one file, found with the lexer (so that comments and strings are
// never mutated).
struct Sites {
  std::vector<Token> semicolons, left_braces, right_braces, names, units;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> imports;  // [begin, end) of the statement
  std::vector<std::string> import_packages;
};

Sites FindSites(const SourceFile& file) {
  DiagnosticSink sink;
  Lexer lexer(file, 0, sink);
  Sites sites;
  bool in_import = false;
  std::uint32_t import_begin = 0;
  std::string package;
  for (Token token = lexer.Next(); token.kind != TokenKind::kEndOfFile; token = lexer.Next()) {
    switch (token.kind) {
      case TokenKind::kSemicolon:
        sites.semicolons.push_back(token);
        if (in_import) {
          sites.imports.emplace_back(import_begin, token.span.end);
          sites.import_packages.push_back(package);
          in_import = false;
        }
        break;
      case TokenKind::kLeftBrace: sites.left_braces.push_back(token); break;
      case TokenKind::kRightBrace: sites.right_braces.push_back(token); break;
      case TokenKind::kImport:
        in_import = true;
        import_begin = token.span.begin;
        package.clear();
        break;
      case TokenKind::kIdentifier:
        if (in_import) {
          package += (package.empty() ? "" : ".") + std::string(token.text);
        } else if (token.text.size() >= 3) {
          sites.names.push_back(token);
        }
        break;
      case TokenKind::kQuantityLiteral:
        if (token.unit != nullptr) sites.units.push_back(token);
        break;
      default: break;
    }
  }
  return sites;
}

// A unit of another dimension: lengths become seconds, everything else millimetres.
std::string OtherUnit(std::string_view unit) {
  static const std::vector<std::string_view> lengths = {"m", "mm", "cm", "um", "km"};
  return std::find(lengths.begin(), lengths.end(), unit) != lengths.end() ? "s" : "mm";
}

std::vector<Mutant> MakeMutants(const fs::path& library, std::size_t per_kind, unsigned seed) {
  std::vector<std::pair<std::string, std::string>> files;  // relative path, text
  for (const auto& entry : fs::recursive_directory_iterator(library)) {
    static const std::vector<std::string> extensions = {".cd",   ".action",  ".skill",
                                                        ".task", ".process", ".workcell"};
    const std::string extension = entry.path().extension().string();
    if (std::find(extensions.begin(), extensions.end(), extension) == extensions.end()) continue;
    files.emplace_back(fs::relative(entry.path(), library).string(), ReadAll(entry.path()));
  }
  std::sort(files.begin(), files.end());
  std::mt19937 random(seed);
  std::vector<Mutant> mutants;
  for (Kind kind : kKinds) {
    std::size_t made = 0;
    for (int attempt = 0; made < per_kind && attempt < 100000; ++attempt) {
      const auto& [path, text] = files[random() % files.size()];
      const SourceFile source(path, text);
      const Sites sites = FindSites(source);
      Mutant mutant{kind, path, text, 0, ""};
      auto remove = [&](const std::vector<Token>& tokens) {
        if (tokens.empty()) return false;
        const Token& token = tokens[random() % tokens.size()];
        mutant.text.erase(token.span.begin, token.span.end - token.span.begin);
        mutant.line = source.Locate(token.span.begin).line;
        return true;
      };
      bool ok = false;
      switch (kind) {
        case Kind::kSemicolon: ok = remove(sites.semicolons); break;
        case Kind::kLeftBrace: ok = remove(sites.left_braces); break;
        case Kind::kRightBrace: ok = remove(sites.right_braces); break;
        case Kind::kImport:
          if (!sites.imports.empty()) {
            const std::size_t i = random() % sites.imports.size();
            const auto [begin, end] = sites.imports[i];
            mutant.text.erase(begin, end - begin);
            mutant.line = source.Locate(begin).line;
            mutant.name = sites.import_packages[i];
            ok = true;
          }
          break;
        case Kind::kName:
          if (!sites.names.empty()) {
            const Token& token = sites.names[random() % sites.names.size()];
            std::string swapped(token.text);
            const std::size_t at = random() % (swapped.size() - 1);
            std::swap(swapped[at], swapped[at + 1]);
            if (swapped == token.text) break;
            mutant.text.replace(token.span.begin, token.text.size(), swapped);
            mutant.line = source.Locate(token.span.begin).line;
            mutant.name = std::string(token.text);
            ok = true;
          }
          break;
        case Kind::kUnit:
          if (!sites.units.empty()) {
            const Token& token = sites.units[random() % sites.units.size()];
            const std::uint32_t unit_begin =
                static_cast<std::uint32_t>(token.unit_text.data() - source.text().data());
            mutant.text.replace(unit_begin, token.unit_text.size(), OtherUnit(token.unit_text));
            mutant.line = source.Locate(token.span.begin).line;
            ok = true;
          }
          break;
      }
      if (!ok) continue;
      mutants.push_back(std::move(mutant));
      ++made;
    }
  }
  return mutants;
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
