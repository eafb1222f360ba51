#include "frontend/overlays.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace lr {
namespace fs = std::filesystem;
namespace {

// `folder` as a key prefix: `/a/b` -> `/a/b/`, the root stays `/`.
std::string FolderPrefix(std::string_view folder) {
  std::string prefix = SourceOverlays::Key(folder);
  if (prefix.empty() || prefix.back() != '/') prefix += '/';
  return prefix;
}

}  // namespace

namespace {

// True for an absolute path that lexically_normal would leave as it is: no empty, `.` or `..`
// part and no trailing `/`. Most lookups are of such paths, and fs::path is slow to build.
bool IsAbsoluteNormal(std::string_view path) {
  if (path.empty() || path[0] != '/') return false;
  if (path.size() == 1) return true;
  if (path.back() == '/') return false;
  for (std::size_t begin = 1; begin <= path.size();) {
    std::size_t end = path.find('/', begin);
    if (end == std::string_view::npos) end = path.size();
    const std::string_view part = path.substr(begin, end - begin);
    if (part.empty() || part == "." || part == "..") return false;
    begin = end + 1;
  }
  return true;
}

}  // namespace

std::string SourceOverlays::Key(std::string_view path) {
  if (IsAbsoluteNormal(path)) return std::string(path);
  fs::path p{std::string(path)};
  if (p.is_relative()) {
    std::error_code ec;
    const fs::path cwd = fs::current_path(ec);
    if (!ec) p = cwd / p;
  }
  std::string key = p.lexically_normal().generic_string();
  if (key.size() > 1 && key.back() == '/') key.pop_back();
  return key;
}

void SourceOverlays::Set(std::string_view path, std::string text) {
  const fs::path given{std::string(path)};
  const fs::path name = given.filename();
  if (path.empty() || name.empty() || name == "." || name == "..") {
    throw std::invalid_argument("SourceOverlays::Set: `" + std::string(path) +
                                "` names a folder, not a file");
  }
  texts_.insert_or_assign(Key(path), std::move(text));
}

bool SourceOverlays::Erase(std::string_view path) {
  const auto it = texts_.find(Key(path));
  if (it == texts_.end()) return false;
  texts_.erase(it);
  return true;
}

const std::string* SourceOverlays::Find(std::string_view path) const {
  if (texts_.empty()) return nullptr;
  const auto it = texts_.find(Key(path));
  return it == texts_.end() ? nullptr : &it->second;
}

bool SourceOverlays::HoldsFolder(std::string_view folder) const {
  if (texts_.empty()) return false;
  const std::string prefix = FolderPrefix(folder);
  const auto it = texts_.lower_bound(prefix);
  return it != texts_.end() && std::string_view(it->first).starts_with(prefix);
}

std::vector<SourceOverlays::Entry> SourceOverlays::List(std::string_view folder) const {
  std::vector<Entry> entries;
  if (texts_.empty()) return entries;
  const std::string prefix = FolderPrefix(folder);
  for (auto it = texts_.lower_bound(prefix);
       it != texts_.end() && std::string_view(it->first).starts_with(prefix); ++it) {
    const std::string_view rest = std::string_view(it->first).substr(prefix.size());
    const std::size_t slash = rest.find('/');
    entries.push_back({std::string(rest.substr(0, slash)), slash != std::string_view::npos});
  }
  // The overlays of one sub-folder need not be adjacent in key order (`a.skill` sorts between
  // `a` and `a/x`), so duplicates are removed after sorting.
  auto order = [](const Entry& a, const Entry& b) {
    return a.name != b.name ? a.name < b.name : a.is_folder < b.is_folder;
  };
  auto same = [](const Entry& a, const Entry& b) {
    return a.name == b.name && a.is_folder == b.is_folder;
  };
  std::sort(entries.begin(), entries.end(), order);
  entries.erase(std::unique(entries.begin(), entries.end(), same), entries.end());
  return entries;
}

}  // namespace lr
