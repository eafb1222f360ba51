#pragma once
/// The server's view of the user's files: the workspace folder and its `lightrocks.toml`, the
/// open documents (whose text stands in for their files), and snapshots — one finished check of
/// all of it that the requests answer from.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "frontend/overlays.h"
#include "lsp/text.h"
#include "pipeline/check.h"
#include "pipeline/config.h"

namespace lr::lsp {

class SymbolIndex;  // lsp/index.h

/// One open document, as the client last sent it.
struct Document {
  std::string path;  // SourceOverlays::Key form
  std::string uri;
  std::string language_id;
  std::int64_t version = 0;
  std::string text;
};

/// A finished check of the workspace with the documents as they were when it started.
struct Snapshot {
  std::uint64_t generation = 0;
  SourceOverlays overlays;                 // the open documents' texts the check read
  std::map<std::string, std::int64_t> versions;  // path key → document version checked
  std::unique_ptr<CheckRun> run;
  /// Path key → index into run->models.files. Shared with the snapshot this one was re-checked
  /// from (a re-check loads the same files): a map of every file of a large workspace copied
  /// and freed on each keystroke cost milliseconds.
  using FileOfPath = std::map<std::string, std::size_t, std::less<>>;
  std::shared_ptr<const FileOfPath> file_of_path = std::make_shared<const FileOfPath>();

  /// The loaded model file at `path` (any form), or null.
  const LoadedFile* FileAt(std::string_view path) const;
  /// The path key of source file `id`.
  std::string PathOf(FileId id) const;
  /// Line starts of source file `id` (built on first use).
  const LineIndex& Lines(FileId id) const;

  /// What the features derive from the snapshot once, on first use (lsp/index.h).
  struct Derived {
    std::mutex mutex;
    std::shared_ptr<const SymbolIndex> index;
    /// Shared by the snapshots of one lineage (each re-checked from the one before, back to a
    /// whole check): the newest symbol index built for any of them, which a later snapshot's
    /// index is updated from, however many snapshots in between were never indexed.
    struct Lineage {
      std::mutex mutex;
      std::shared_ptr<const SymbolIndex> newest;
    };
    std::shared_ptr<Lineage> lineage = std::make_shared<Lineage>();
  };
  mutable Derived derived;

 private:
  mutable std::mutex lines_mutex_;
  mutable std::map<FileId, std::unique_ptr<LineIndex>> lines_;
};

struct WorkspaceSettings {
  std::string folder;    // the workspace folder (absolute); empty: none
  std::string workcell;  // initializationOptions.workcell, relative to the folder or absolute
};

class Workspace {
 public:
  /// Reads `lightrocks.toml` in the folder (or none); `error` is set when it is invalid, and
  /// the folder is then its own root.
  void Configure(const WorkspaceSettings& settings, std::string& error);

  const WorkspaceSettings& settings() const { return settings_; }
  const Config& config() const { return config_; }
  /// The model roots: the configuration's, else the folder.
  const std::vector<std::string>& roots() const { return roots_; }
  /// The workcell's absolute path, empty when none is configured.
  const std::string& workcell() const { return workcell_; }
  /// True when `path` lies under one of the roots (or is the workcell).
  bool InRoots(std::string_view path) const;

  /// Checks the roots and every document in `documents` (those outside the roots as files of
  /// their own) with the documents' texts. With `previous` (a snapshot of this workspace, its
  /// files unchanged on disk since), re-checks only what the documents' edits since then reach
  /// (Recheck), which falls back to a whole check when an edit changes what is declared.
  std::unique_ptr<Snapshot> Check(const std::map<std::string, Document>& documents,
                                  std::uint64_t generation, const Snapshot* previous = nullptr) const;

 private:
  /// The documents' edits since `previous` as changed files (closed documents get their disk
  /// text back); nullopt when the set of checked files may have changed (a document outside the
  /// roots opened or closed, a closed file that cannot be read).
  std::optional<std::vector<ChangedFile>> EditsSince(const Snapshot& previous,
                                                     const SourceOverlays& overlays) const;

  WorkspaceSettings settings_;
  Config config_;
  // Shared by the copies the checker takes: a check parses only the files that changed.
  std::shared_ptr<ParseCache> parse_cache_ = std::make_shared<ParseCache>();
  std::vector<std::string> roots_;
  std::string workcell_;
};

}  // namespace lr::lsp
