#pragma once
// Seeded single mutations of a model library, the kind of mistake a user makes while typing: a
// `;`, `{` or `}` removed, an import removed, two letters of a name swapped, a unit swapped for
// one of another dimension. Used by the mutation test (one mistake, one finding) and the
// re-check test (an edit re-checked incrementally gives the whole check's findings).

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/lexer.h"
#include "frontend/source.h"

namespace lr::mutants {

inline std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

enum class Kind { kSemicolon, kLeftBrace, kRightBrace, kImport, kName, kUnit };
constexpr Kind kKinds[] = {Kind::kSemicolon, Kind::kLeftBrace, Kind::kRightBrace,
                           Kind::kImport,    Kind::kName,      Kind::kUnit};

inline const char* KindName(Kind kind) {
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

inline bool IsSyntax(Kind kind) {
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

inline Sites FindSites(const SourceFile& file) {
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
inline std::string OtherUnit(std::string_view unit) {
  static const std::vector<std::string_view> lengths = {"m", "mm", "cm", "um", "km"};
  return std::find(lengths.begin(), lengths.end(), unit) != lengths.end() ? "s" : "mm";
}

inline std::vector<Mutant> MakeMutants(const std::filesystem::path& library, std::size_t per_kind, unsigned seed) {
  std::vector<std::pair<std::string, std::string>> files;  // relative path, text
  for (const auto& entry : std::filesystem::recursive_directory_iterator(library)) {
    static const std::vector<std::string> extensions = {".cd",   ".action",  ".skill",
                                                        ".task", ".process", ".workcell"};
    const std::string extension = entry.path().extension().string();
    if (std::find(extensions.begin(), extensions.end(), extension) == extensions.end()) continue;
    files.emplace_back(std::filesystem::relative(entry.path(), library).string(), ReadAll(entry.path()));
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

}  // namespace lr::mutants
