#pragma once
/// The skill of a synthetic library (lr_gen_library) that the editing benchmarks edit: the first
/// in path order with a node `n0` and a transition on one of its outcomes, so that hovers and
/// completions have something to find.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace lr::bench {

struct EditedSkill {
  std::string path;  // generic form
  std::string text;
};

inline std::optional<EditedSkill> FindEditedSkill(const std::filesystem::path& library) {
  std::vector<std::filesystem::path> skills;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(library)) {
    if (entry.path().extension() == ".skill") skills.push_back(entry.path());
  }
  std::sort(skills.begin(), skills.end());
  for (const std::filesystem::path& path : skills) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    if (text.str().find(" n0;") == std::string::npos || text.str().find("n0:") == std::string::npos) continue;
    return EditedSkill{path.generic_string(), text.str()};
  }
  return std::nullopt;
}

}  // namespace lr::bench
