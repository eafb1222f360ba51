// The libFuzzer dictionaries of tests/fuzz/ keep up with the languages: each model-language
// dictionary holds every keyword and punctuation token of frontend/token.h and every unit and
// quantity type of frontend/units.cc, and every dictionary parses as libFuzzer reads it (a bad
// line makes libFuzzer refuse the whole file).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string>

#include "frontend/token.h"
#include "frontend/units.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(LR_SOURCE_DIR) / "tests/fuzz";

// One entry as libFuzzer's ParseDictionaryFile reads it: `name="value"` or `"value"`, with the
// escapes `\\`, `\"` and `\xAB`; nullopt for a malformed line.
std::optional<std::string> ParseEntry(std::string_view line) {
  const std::size_t open = line.find('"');
  if (open == std::string_view::npos || line.size() < open + 2 || line.back() != '"') {
    return std::nullopt;
  }
  std::string value;
  for (std::size_t i = open + 1; i + 1 < line.size(); ++i) {
    if (line[i] != '\\') {
      value += line[i];
      continue;
    }
    if (i + 2 >= line.size()) return std::nullopt;
    const char next = line[++i];
    if (next == '\\' || next == '"') {
      value += next;
    } else if (next == 'x' && i + 3 < line.size()) {
      value += static_cast<char>(std::stoi(std::string(line.substr(i + 1, 2)), nullptr, 16));
      i += 2;
    } else {
      return std::nullopt;
    }
  }
  return value;
}

std::set<std::string> ReadDictionary(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::set<std::string> entries;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::optional<std::string> entry = ParseEntry(line);
    EXPECT_TRUE(entry.has_value()) << path.filename() << ":" << number << ": " << line;
    if (entry) entries.insert(*entry);
  }
  return entries;
}

TEST(FuzzDictionaries, EveryDictionaryParses) {
  std::size_t dictionaries = 0;
  for (const auto& file : fs::directory_iterator(kFuzzDir)) {
    if (file.path().extension() != ".dict") continue;
    ++dictionaries;
    EXPECT_FALSE(ReadDictionary(file.path()).empty()) << file.path();
  }
  EXPECT_EQ(dictionaries, 9u);
}

TEST(FuzzDictionaries, ModelDictionariesHoldEveryKeywordUnitAndQuantityType) {
  std::vector<std::string> words = {
#define LR_TOKEN_SPELLING(kind, spelling) spelling,
      LR_KEYWORDS(LR_TOKEN_SPELLING) LR_PUNCTUATION(LR_TOKEN_SPELLING)
#undef LR_TOKEN_SPELLING
  };
  for (const Unit& unit : AllUnits()) words.emplace_back(unit.spelling);
  for (const QuantityType& type : AllQuantityTypes()) words.emplace_back(type.name);
  for (const char* name : {"cd", "action", "net", "workcell"}) {
    const std::set<std::string> entries = ReadDictionary(kFuzzDir / (std::string(name) + ".dict"));
    for (const std::string& word : words) {
      EXPECT_TRUE(entries.contains(word)) << "`" << word << "` is missing from " << name << ".dict";
    }
  }
}

}  // namespace
}  // namespace lr
