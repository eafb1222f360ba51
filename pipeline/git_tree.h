#pragma once
/// One version of a model library for `diff`: a folder as it is on disk, or a git revision read
/// out of the repository into memory. A revision never touches the user's work tree, index or
/// refs: its blobs are read with `git ls-tree` and `git cat-file --batch`; model files become
/// in-memory sources (frontend/overlays.h) under an empty temporary folder, and the other files
/// (robot descriptions, meshes) are written into that folder only when asked, for `--workcell`.
/// The folder is removed with the tree.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frontend/overlays.h"

namespace lr {

/// A process run to its end: exit status and everything it wrote.
struct ProcessResult {
  bool started = false;  // false: the program could not be run at all
  int exit_code = -1;    // 128 + signal when it was killed
  std::string out;
  std::string err;
};

/// Runs `argv` (argv[0] looked up in PATH, no shell) with `input` on its stdin.
ProcessResult RunProcess(const std::vector<std::string>& argv, const std::string& input = {});

/// The git work tree that holds `folder`: its top folder and where `folder` lies in it
/// (`sub/dir/`, empty at the top, as `git rev-parse --show-prefix`).
struct GitCheckout {
  std::string top;
  std::string prefix;
};
/// @param why  when given and git ran but found no work tree, what git said (its first line)
std::optional<GitCheckout> FindGitCheckout(const std::string& folder, std::string* why = nullptr);

/// The commit `revision` names in the repository at `top` (40 hex digits), or nullopt.
std::optional<std::string> ResolveCommit(const std::string& top, const std::string& revision);

/// Files renamed between two commits by git's rename detection (`git diff -M`), old path to
/// new, relative to the top of the repository.
std::map<std::string, std::string> GitRenames(const std::string& top, const std::string& base,
                                              const std::string& head);

/// A new empty folder under the system's temporary folder, removed with this object.
class TemporaryFolder {
 public:
  /// Null when it cannot be created.
  static std::unique_ptr<TemporaryFolder> Create();
  ~TemporaryFolder();
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  explicit TemporaryFolder(std::string path) : path_(std::move(path)) {}
  std::string path_;
};

/// The kind of a version.
enum class TreeKind { kFolder, kRevision };

/// Why ModelTree::Open gave no tree.
enum class TreeProblem {
  kNone,
  kNotAVersion,  // neither a folder nor a revision of the repository (or no repository)
  kNoGit,        // no folder, and git cannot be run to read it as a revision
  kUnreadable,   // a revision git could not list or read, or its files could not be written
};

class ModelTree {
 public:
  ModelTree(const ModelTree&) = delete;
  ModelTree& operator=(const ModelTree&) = delete;

  /// `spec` as a folder (when one exists at that path) or as a revision of the repository that
  /// holds the folder `repository` (empty: the working directory), whose place in that
  /// repository becomes the revision's root. Returns null and sets `error` (one line) when it
  /// is neither, or when git cannot read it.
  /// @param place  for a revision: the folder its top is read into (created if missing; the
  ///   caller removes it). Two revisions may share one place when nothing is written.
  /// @param write_other_files  also write the files that are not models into `place` (robot
  ///   descriptions and meshes that `--workcell` reads from disk)
  /// @param reuse  a tree read before (or null), whose texts of the blobs this one shares are
  ///   copied instead of read from git again
  /// @param problem  set with `error`
  static std::unique_ptr<ModelTree> Open(const std::string& spec, const std::string& repository,
                                         const std::string& place, bool write_other_files,
                                         std::string& error, TreeProblem& problem,
                                         const ModelTree* reuse = nullptr);

  TreeKind kind() const { return kind_; }
  const std::string& spec() const { return spec_; }
  /// The commit of a revision; empty for a folder.
  const std::string& commit() const { return commit_; }
  /// The top of the user's git work tree a revision was read from; empty for a folder.
  const std::string& repository_top() const { return repository_top_; }
  /// Where the version's paths are relative to: the folder, or for a revision the place of the
  /// working directory in the materialised tree. Absolute and lexically normal.
  const std::string& root() const { return root_; }
  /// The top of the repository in the materialised tree (revisions), else `root()`.
  const std::string& top() const { return top_; }
  /// Put before a root-relative path when it is shown: the folder as given (`old/`) for a
  /// folder, empty for a revision (its paths are where they are in the work tree).
  const std::string& display_prefix() const { return display_prefix_; }
  /// The model files of a revision (or of a folder read into memory), in memory; else null.
  const SourceOverlays* overlays() const { return in_memory_ ? &overlays_ : nullptr; }
  bool in_memory() const { return in_memory_; }

  /// Reads the model files of a folder version below `folders` (relative to its root) into
  /// memory under the empty folder `place`, which becomes its root: so that it shares its paths
  /// with a revision read there (and HEAD's check can re-check BASE's). Its other files are still
  /// read from the folder. False, with the tree unchanged, when a folder is outside the root or
  /// holds a symbolic link, an unreadable entry or a file over `max_bytes`.
  bool ReadIntoMemory(const std::vector<std::string>& folders, const std::string& place,
                      std::size_t max_bytes);

  /// The absolute paths of the model files and of the SRDFs in memory, sorted (empty for a
  /// folder on disk).
  const std::vector<std::string>& model_paths() const { return model_paths_; }
  const std::vector<std::string>& srdf_paths() const { return srdf_paths_; }

  /// Where a path of the command line (a model path, the workcell) is in this version,
  /// absolute: a relative path below the root; an absolute one in the user's work tree (a
  /// revision) or in the folder (a folder version) at its place in the version. Nullopt when it
  /// lies outside the version: a revision's outside the repository (its files there would be
  /// the disk's, not the revision's), a folder version's outside the folder.
  std::optional<std::string> Locate(const std::string& path) const;

  /// The text of the file at root-relative `path` in this version (from memory for a
  /// revision, from disk for a folder), or nullopt.
  std::optional<std::string> ReadFile(const std::string& path) const;

  /// The `lightrocks.toml` that applies at the root: for a folder the one in it, for a revision
  /// the nearest one from the root up to the top of the repository. Its path (absolute, in the
  /// tree) and text.
  std::optional<std::pair<std::string, std::string>> FindConfig() const;

 private:
  ModelTree() = default;
  bool ReadRevision(const GitCheckout& checkout, const std::string& place, bool write_other_files,
                    const ModelTree* reuse, std::string& error);

  TreeKind kind_ = TreeKind::kFolder;
  bool in_memory_ = false;
  std::string folder_;  // a folder read into memory: where its files are on disk
  std::string spec_;
  std::string commit_;
  std::string repository_top_;
  std::string root_;
  std::string top_;
  std::string display_prefix_;
  SourceOverlays overlays_;
  std::map<std::string, std::string> other_texts_;  // `lightrocks.toml` files, top-relative
  /// The model files' blobs by top-relative path: object id and text (in overlays_).
  std::map<std::string, std::pair<std::string, const std::string*>> blobs_;
  std::vector<std::string> model_paths_;
  std::vector<std::string> srdf_paths_;
};

}  // namespace lr
