#pragma once
/// Source files and spans: every AST node and every diagnostic points into a file held here.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace lr {

/// Index of a file in a SourceManager. `kNoFile` marks a span that points nowhere (e.g. a
/// finding about the command line).
using FileId = std::uint32_t;
inline constexpr FileId kNoFile = 0xffffffffu;

/// A half-open byte range [begin, end) in one file.
struct Span {
  FileId file = kNoFile;
  std::uint32_t begin = 0;
  std::uint32_t end = 0;

  bool valid() const { return file != kNoFile; }
  friend bool operator==(const Span&, const Span&) = default;
};

/// Joins two spans of the same file into the smallest span covering both.
Span Cover(Span a, Span b);

/// 1-based line and column; the column counts Unicode code points (an invalid UTF-8 byte counts
/// as one), as rustc and most editors do.
struct LineCol {
  std::uint32_t line = 1;
  std::uint32_t column = 1;
};

/// One loaded file. `path` is the path as the user gave it or as it was found under a root.
class SourceFile {
 public:
  SourceFile(std::string path, std::string text);

  const std::string& path() const { return path_; }
  std::string_view text() const { return text_; }
  LineCol Locate(std::uint32_t offset) const;
  /// The text of 1-based line `line` without its line break.
  std::string_view Line(std::uint32_t line) const;
  std::uint32_t line_count() const { return static_cast<std::uint32_t>(line_starts_.size()); }

 private:
  std::string path_;
  std::string text_;
  std::vector<std::uint32_t> line_starts_;
};

/// Owns every file of a run. Files are never removed, so references stay valid. A copy shares
/// the files (they are immutable), so that a re-check can start from the last one's sources and
/// replace only what changed.
class SourceManager {
 public:
  FileId Add(std::string path, std::string text);
  /// Reserves `count` ids for files filled in later with `Fill` (in any order, from any thread,
  /// one thread per id), so that files can be read and parsed in parallel.
  FileId Reserve(std::size_t count);
  void Fill(FileId id, std::string path, std::string text);
  /// Gives file `id` a new text (its path stays). References into this manager's old file stay
  /// valid for whoever still holds it (an earlier manager sharing it).
  void Replace(FileId id, std::string text);
  const SourceFile& file(FileId id) const { return *files_[id]; }
  std::size_t size() const { return files_.size(); }

 private:
  std::vector<std::shared_ptr<const SourceFile>> files_;
};

/// Number of code points in `text` (invalid bytes count one each).
std::uint32_t CountCodePoints(std::string_view text);

}  // namespace lr
