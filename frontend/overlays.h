#pragma once
/// In-memory sources that stand in for files: path → text. The model loader (loader.h) and the
/// robot description reader read an overlay instead of the file at its path (an editor's unsaved
/// buffer overrides its file), and a folder search finds an overlay whose file does not exist as
/// if it were there, in folders that need not exist either.
///
/// Paths are compared absolute and lexically normal: `models/./a/../B.skill` is
/// `$PWD/models/B.skill`, a relative path being made absolute against the working directory when
/// it is looked up. Symbolic links are not resolved: an overlay stands in for the path it was
/// given, not for another path that leads to the same file.

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace lr {

class SourceOverlays {
 public:
  /// Adds the text of `path`, or replaces the one it had.
  /// @throws std::invalid_argument when `path` names a folder rather than a file (it is empty or
  /// ends in `/`, `.` or `..`).
  void Set(std::string_view path, std::string text);
  /// Removes the overlay of `path`; false when it had none.
  bool Erase(std::string_view path);
  /// The text that stands in for the file at `path`, or nullptr.
  const std::string* Find(std::string_view path) const;
  /// True when an overlay lies inside `folder` (at any depth): the folder exists for a search.
  bool HoldsFolder(std::string_view folder) const;

  /// What the overlays put directly inside a folder.
  struct Entry {
    std::string name;  // file or folder name, no `/`
    bool is_folder = false;
  };
  /// The overlays directly in `folder` and the sub-folders that hold overlays, each once, in
  /// name order.
  std::vector<Entry> List(std::string_view folder) const;

  /// Every overlay: path key → text, in key order.
  const std::map<std::string, std::string, std::less<>>& entries() const { return texts_; }
  bool empty() const { return texts_.empty(); }
  std::size_t size() const { return texts_.size(); }

  /// The absolute, lexically normal form overlays are compared in (generic `/` separators, no
  /// trailing `/` except for the root).
  static std::string Key(std::string_view path);

 private:
  std::map<std::string, std::string, std::less<>> texts_;  // Key(path) -> text
};

}  // namespace lr
