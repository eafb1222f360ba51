#pragma once
// The stages of a diff over two checked versions, shared by diff.cc, diff_semantic.cc and
// diff_kinematic.cc. Not for other phases: pipeline/diff.h is the entry.

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "frontend/loader.h"
#include "pipeline/check.h"
#include "pipeline/config.h"
#include "pipeline/diff.h"
#include "pipeline/git_tree.h"

namespace lr::internal {

using UsersMap = std::unordered_map<const ModelSymbol*, std::vector<const ModelSymbol*>>;

/// One version, checked.
struct DiffSide {
  std::unique_ptr<ModelTree> tree;
  Config config;
  CheckOptions check;
  /// The version's own parse cache when it has one (its files on disk): what a later check of
  /// the same version (the kinematic comparison's) reuses. check.parse_cache points at it.
  std::unique_ptr<ParseCache> cache;
  std::unique_ptr<CheckRun> run;
  std::string workcell;  // absolute, in the tree; empty without one
  /// Per file of run->models.files: its path relative to the tree's root (`/`-separated).
  std::vector<std::string> relative;
  /// Root-relative path to the index in run->models.files.
  std::map<std::string, std::size_t> file_by_path;
  std::map<std::string, const ModelSymbol*, std::less<>> model_by_name;

  const Program& program() const { return *run->program; }
  UsersMap users;  // of program(), filled by CompareModels
  /// The path `relative` is shown with (DiffResult::sources).
  std::string Shown(const std::string& relative_path) const {
    return tree->display_prefix() + relative_path;
  }
};

struct DiffSession {
  DiffOptions options;
  std::unique_ptr<TemporaryFolder> temporary;  // where revisions are read into; last to go
  DiffSide base, head;
  /// BASE's root-relative path to HEAD's, for every file in both (renamed ones under their new
  /// name); files of only one version are not in it.
  std::map<std::string, std::string> base_to_head;
  /// The models the change touches: changed, added or removed, and everything that uses one.
  std::set<const ModelSymbol*> changed_base, changed_head;  // their own file changed
  std::set<const ModelSymbol*> reached_base, reached_head;  // changed or using a changed one
  /// BASE's model of a HEAD model (by renamed file, else by qualified name).
  std::map<const ModelSymbol*, const ModelSymbol*> base_of;
  /// With a workcell: the mean simulated duration (s) of each action instance by its path from
  /// the simulated root (`ScrewAssembly/first/pick/open`), as `analyze --workcell` takes them;
  /// the probabilities' expected times use them (CompareSemantics after the kinematic phase).
  std::optional<std::map<std::string, double>> durations_base, durations_head;
  DiffResult result;
};

/// Opens both versions and checks them (the second reusing the first's syntax trees where a
/// file is unchanged). False with result.problem set when it cannot.
bool OpenVersions(const DiffOptions& options, bool write_other_files, DiffSession& session);
/// Files and models that changed, and the models the change reaches (result.files, models,
/// reached; session.changed_*, reached_*, base_of).
void CompareModels(DiffSession& session);
/// Reachability, probabilities and generated code of the reached models.
void CompareSemantics(DiffSession& session);
/// Findings of both versions matched by fingerprint (result.findings, sources); last, after
/// every phase has added its findings to the runs.
void CompareFindings(DiffSession& session);

/// The models `model` uses directly: its nodes' models, the class diagrams of the interfaces
/// its parameters and calls name.
std::vector<const ModelSymbol*> UsedModels(const Program& program, const ModelSymbol& model);

/// Who uses each model directly (UsedModels turned around); a model nobody uses is not in it.
UsersMap UsersOf(const Program& program);

/// The models that use one of `seeds` directly or through others, and the seeds.
std::set<const ModelSymbol*> UsersClosure(const UsersMap& users,
                                          const std::set<const ModelSymbol*>& seeds);

bool IsNet(ast::ModelKind kind);

}  // namespace lr::internal
