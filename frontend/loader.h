#pragma once
/// Loader: finds the model files under the given paths and model-path roots, reads and parses
/// each once, and checks that packages match folders (LR006) and model names match file names
/// (LR005). A file that fails to parse never stops the others from loading.
///
/// Sources may be in memory (LoadOptions::overlays): an editor's unsaved buffer stands in for its
/// file, and a library held in memory alone (`use_disk = false`) loads without touching the disk,
/// as the fuzz targets of tests/fuzz/ do.

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "frontend/ast.h"
#include "frontend/diagnostic.h"
#include "frontend/overlays.h"
#include "frontend/source.h"

namespace lr {

/// Parsed files kept from one load to the next (an editor's checks, a fuzzer's library): a file
/// read with the same path, id and text as when it was stored is not parsed again; its tree and
/// its syntax findings are reused. The trees are immutable and shared, so a load that reuses
/// them and the load they came from may both live on. Safe to use from several threads.
class ParseCache {
 public:
  struct Entry {
    FileId id = kNoFile;
    std::uint32_t error_limit = 0;  // of the sink the findings were made for
    std::string text;
    std::shared_ptr<const ast::ModelFile> ast;
    std::vector<Diagnostic> diagnostics;  // of the lexer and the parser
  };
  /// The entry of `path` if it was parsed as `id` from exactly `text`, its findings limited to
  /// `error_limit` errors.
  std::shared_ptr<const Entry> Find(const std::string& path, FileId id, std::string_view text,
                                    std::uint32_t error_limit) const;
  void Store(const std::string& path, std::shared_ptr<const Entry> entry);
  /// Forgets every path not in `paths` (the files of the last load), so that the cache holds
  /// what one load holds.
  void Retain(const std::vector<std::string>& paths);
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const Entry>, std::less<>> entries_;
};

struct LoadOptions {
  /// Files or folders to check. Folders are searched recursively for model files.
  std::vector<std::string> paths;
  /// Model-path roots (`-I`). Empty: each given folder is a root, and a given file's root is the
  /// folder its package declaration implies.
  std::vector<std::string> roots;
  /// Larger files are not read (bounded memory on hostile input).
  std::size_t max_file_bytes = 64u << 20;
  /// Glob patterns (`*`, `?`, `**`) of files skipped when a folder is searched, matched against
  /// the file's absolute path. A folder given explicitly inside an excluded `dir/**` is searched.
  std::vector<std::string> exclude;
  /// Extra model files to load as context, not as requested (e.g. the `--workcell` file).
  std::vector<std::string> extra_files;
  /// In-memory sources (not owned; must outlive the call; null: none). An overlay is read
  /// instead of the file at its path, and an overlay whose file does not exist is found by the
  /// folder search as if it were there, in folders that need not exist either: a path, a root or
  /// an extra file may name them. Exclusion and `max_file_bytes` apply to overlays as to files.
  /// Paths are matched absolute and lexically normal, without resolving symbolic links
  /// (overlays.h).
  const SourceOverlays* overlays = nullptr;
  /// False: the disk is not looked at, only `overlays` exist. A library that is all in memory
  /// then loads without reading the disk (fuzzing, tests).
  bool use_disk = true;
  /// Trees of an earlier load to reuse where the text is unchanged (not owned; null: none).
  ParseCache* parse_cache = nullptr;
};

struct LoadedFile {
  FileId id = kNoFile;
  std::string display_path;  // as found: root or user path joined with the relative path
  std::string root;          // display form of the root it lies under
  std::string folder_package;  // the package its folder implies ("" at the root)
  bool requested = false;      // under one of the given paths: its findings are reported
  /// The syntax tree, never null; shared with the parse cache and later loads that reuse it.
  std::shared_ptr<const ast::ModelFile> ast;
};

/// A problem with the file system rather than with a model. `fatal` ones end the run with
/// exit code 2 (a missing path or unreadable folder); the rest are reported and skipped.
struct IoProblem {
  std::string message;
  bool fatal = true;
};

struct ModelSet {
  SourceManager sources;
  std::vector<LoadedFile> files;
  std::vector<IoProblem> io_problems;
  std::vector<std::string> roots;  // display form, in order

  const LoadedFile* FindByPath(std::string_view display_path) const;
};

auto LoadModels(const LoadOptions& options, DiagnosticSink& sink) -> ModelSet;

/// A new text for one file of a load, by its index in `ModelSet::files`.
struct ChangedText {
  std::size_t file_index;
  std::string text;
};

/// The load `previous` with the files of `changed` given their new texts: the other files, their
/// trees and their sources are shared, not read again. Reports what a load reports about the
/// changed files only (syntax, layout). Returns nullopt when a load of the folders would differ
/// in more than those files' trees: a text over `max_file_bytes`, or a changed package
/// declaration (which moves a file's root when it lies under none).
std::optional<ModelSet> ReloadFiles(const ModelSet& previous, const std::vector<ChangedText>& changed,
                                    std::size_t max_file_bytes, ParseCache* parse_cache,
                                    DiagnosticSink& sink);

/// Shell-style glob match over `/`-separated paths: `*` and `?` stay within one path part,
/// `**` spans any number of parts.
bool GlobMatch(std::string_view pattern, std::string_view path);

/// Model-file extensions (`.cd`, `.action`, …).
bool IsModelFileName(std::string_view filename);

}  // namespace lr
