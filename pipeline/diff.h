#pragma once
/// `lightrocks diff BASE HEAD`: what a change does to a model library. BASE and HEAD are
/// folders or git revisions (pipeline/git_tree.h: read from the repository, never checked out
/// into the user's work tree); each is checked once, and the two results are compared:
///
/// - findings new, unchanged, updated and absent (fixed), matched by a fingerprint that does
///   not depend on where a version was read from, nor on a file's renaming or a line's moving;
/// - the files and models that changed, and the nets a changed model reaches through the
///   node-use graph (the blast radius);
/// - semantic changes of the models the change reaches: outcomes that can now or no longer be
///   reached, nodes that became unreachable or reachable, outcome and success probabilities and
///   expected cycle times (docs/probability.md), the generated C++ of each model;
/// - with a workcell (RunKinematicDiff, pipeline/diff_kinematic.h): taught poses and motions whose
///   verdict changed, verified only for the nets the change reaches.
///
/// Nothing here writes to a stream; reports/diff_report.h renders the result.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "frontend/ast.h"
#include "frontend/diagnostic.h"
#include "frontend/source.h"
#include "pipeline/config.h"

namespace lr {

struct DiffOptions {
  std::string base;  // a folder, or a git revision of the repository at `repository`
  std::string head;
  /// Model files or folders inside each version, relative to its root (the folder; for a
  /// revision, the place of `repository` in it). Empty: the configured roots, else the root.
  std::vector<std::string> paths;
  /// A workcell inside each version, as `paths`: its taught poses are checked (LR109); its poses
  /// and motions are compared by RunKinematicDiff only.
  std::string workcell;
  /// A configuration file read for both versions, its paths relative to each version's root.
  /// Empty: each version's own `lightrocks.toml` (a revision's as it is in that revision).
  std::string config;
  /// Where revisions are looked up (the git work tree holding it); empty: the working directory.
  std::string repository;
  std::uint32_t error_limit = 100;
  bool werror = false;  // new warnings fail the diff too
};

/// Where a version came from.
struct DiffVersion {
  std::string spec;  // as given
  bool revision = false;
  std::string commit;     // of a revision
  std::size_t files = 0;  // model files checked
  std::size_t errors = 0, warnings = 0, notes = 0;
};

/// How a finding of HEAD relates to BASE (SARIF `baselineState`).
enum class FindingState : std::uint8_t {
  kNew,        // only in HEAD
  kUpdated,    // in both, changed: the same code on the same line, or the same message elsewhere
  kAbsent,     // only in BASE: fixed by the change
  kUnchanged,  // in both
};

struct FindingChange {
  FindingState state = FindingState::kNew;
  /// As in HEAD, or as in BASE for kAbsent; its spans point into DiffResult::sources.
  Diagnostic finding;
  std::optional<Diagnostic> before;  // kUpdated: as it was in BASE
  /// 16 hex digits. It hashes what reports/fingerprint.h hashes (code, file, line text,
  /// message) with the file's path in HEAD (a renamed file's new path for both versions), so
  /// that a diff run at the top of a repository gives the fingerprints `check` gives there.
  std::string fingerprint;
};

enum class FileChangeKind : std::uint8_t { kAdded, kRemoved, kModified, kRenamed };

/// A model file that differs between the versions (paths as shown, see DiffResult::sources).
struct FileChange {
  FileChangeKind kind = FileChangeKind::kModified;
  std::string base_path;     // empty for kAdded
  std::string head_path;     // empty for kRemoved
  bool text_changed = true;  // kRenamed: whether the text changed too
};

enum class ModelChangeKind : std::uint8_t { kAdded, kRemoved, kModified, kRenamed };

struct ModelChange {
  ModelChangeKind kind = ModelChangeKind::kModified;
  ast::ModelKind model_kind = ast::ModelKind::kAction;
  std::string name;           // qualified, as in HEAD (BASE for kRemoved)
  std::string previous_name;  // kRenamed: as in BASE
  std::string path;           // its file as shown (HEAD's; BASE's for kRemoved)
};

/// A model the change reaches without changing it: it uses a changed model as a node (or a
/// changed class diagram's interfaces), directly or through other models.
struct ReachedModel {
  ast::ModelKind kind = ast::ModelKind::kProcess;
  std::string name;  // qualified, as in HEAD
  /// The changed models below it, by qualified name (empty when over 100 models changed).
  std::vector<std::string> through;
  bool top_level = false;  // no loaded model uses it
};

/// An outcome that a model can now or no longer finish with, or a node of a net that became
/// reachable or unreachable from `start` (docs/language.md, Reachability).
struct ReachabilityChange {
  enum class Subject : std::uint8_t { kOutcome, kNode };
  Subject subject = Subject::kOutcome;
  ast::ModelKind model_kind = ast::ModelKind::kSkill;
  std::string model;       // qualified, as in HEAD
  std::string name;        // the outcome or node
  bool reachable = false;  // in HEAD
};

/// A number of the probabilistic analysis of a net that changed.
struct ProbabilityChange {
  enum class Quantity : std::uint8_t { kSuccessProbability, kOutcomeProbability, kExpectedTime };
  Quantity quantity = Quantity::kSuccessProbability;
  ast::ModelKind model_kind = ast::ModelKind::kProcess;
  std::string model;    // qualified, as in HEAD
  std::string outcome;  // kOutcomeProbability
  double before = 0;    // a probability, or s (+infinity: the net may never finish)
  double after = 0;
  /// The gate this change crosses (lightrocks.toml `[diff]`), in the quantity's unit: a
  /// probability drop, a relative growth (0.05) or an increase in s.
  enum class Gate : std::uint8_t { kNone, kSuccessDrop, kTimeGrowth, kTimeIncrease };
  Gate crossed = Gate::kNone;
  double limit = 0;

  double absolute() const { return after - before; }
  /// (after − before) / before; nullopt when `before` is 0 or either is infinite.
  std::optional<double> relative() const {
    if (before == 0 || !std::isfinite(before) || !std::isfinite(after)) return std::nullopt;
    return (after - before) / before;
  }
};

/// A model whose generated C++ (`lightrocks generate --target cpp`) differs.
struct GeneratedCodeChange {
  ast::ModelKind model_kind = ast::ModelKind::kSkill;
  std::string model;  // qualified, as in HEAD
  std::size_t lines_before = 0, lines_after = 0;
};

/// The verdict of a taught pose or a motion in one version (RunKinematicDiff).
enum class KinematicVerdict : std::uint8_t {
  kNotChecked,  // not in this version, or no change reaches it
  kOk,
  kWarning,      // pose: reachable and collision-free, with LR607 or LR608
  kUnreachable,  // pose: LR601 (no IK solution, or taught joints outside the limits)
  kCollides,     // pose: LR602; compliant motion: contact where none is allowed
  kDetourFound,  // motion: LR603
  kNoPath,       // motion: LR604
  kSingular,     // motion: LR605
  kStopped,      // motion: a compliant motion ended early
  kUnverified,   // motion: on a path where it could not be checked
};

struct PoseChange {
  std::string pose;
  KinematicVerdict before = KinematicVerdict::kNotChecked;
  KinematicVerdict after = KinematicVerdict::kNotChecked;
};

struct MotionChange {
  /// The simulated root (process, task or skill) it runs in, qualified: two roots may name
  /// their instances alike.
  std::string process;
  std::string where;  // the action's instance path from the root, `ScrewAssembly/first/pick/descend`
  std::string from, to;
  KinematicVerdict before = KinematicVerdict::kNotChecked;
  KinematicVerdict after = KinematicVerdict::kNotChecked;
};

/// Why a diff did not get to compare; kNone when it did.
enum class DiffProblem : std::uint8_t {
  kNone,
  kVersion,  // BASE or HEAD is neither a folder nor a revision, or git could not read it
  kNoGit,    // BASE or HEAD is no folder, and git, which would read it as a revision, cannot run
  kConfig,   // a configuration file is unreadable or invalid
  kIo,       // a fatal I/O problem of a check (a path in neither version or outside one, no
             // temporary folder, …)
};

struct DiffResult {
  DiffProblem problem = DiffProblem::kNone;
  std::string problem_message;  // one line

  DiffVersion base, head;
  /// The files the findings point into, each under the path it is shown with: for a revision,
  /// as in the work tree relative to the working directory; for a folder, below that folder.
  SourceManager sources;
  /// New, updated, absent, then unchanged; each group by file, position, code and message.
  std::vector<FindingChange> findings;
  std::vector<FileChange> files;
  std::vector<ModelChange> models;
  std::vector<ReachedModel> reached;
  std::vector<ReachabilityChange> reachability;
  std::vector<ProbabilityChange> probabilities;
  std::vector<GeneratedCodeChange> generated_code;
  bool kinematic = false;  // poses and motions were compared (RunKinematicDiff)
  std::string workcell;    // its path as shown
  std::vector<PoseChange> poses;
  std::vector<MotionChange> motions;
  /// How the kinematic comparison got its simulations: BASE's roots simulated, HEAD's simulated,
  /// and HEAD's taken over from BASE because the change provably does not reach them.
  struct KinematicRoots {
    std::size_t base_simulated = 0, head_simulated = 0, head_reused = 0;
  } kinematic_roots;
  DiffThresholds thresholds;  // HEAD's `[diff]`
  bool werror = false;

  bool ok() const { return problem == DiffProblem::kNone; }
  std::size_t Count(FindingState state) const {
    return static_cast<std::size_t>(
        std::count_if(findings.begin(), findings.end(),
                      [&](const FindingChange& f) { return f.state == state; }));
  }
  std::size_t Count(FindingState state, Severity severity) const {
    return static_cast<std::size_t>(
        std::count_if(findings.begin(), findings.end(), [&](const FindingChange& f) {
          return f.state == state && f.finding.severity == severity;
        }));
  }
  /// New findings that fail the diff: errors, and warnings with `werror`.
  std::size_t FailingNewFindings() const {
    return Count(FindingState::kNew, Severity::kError) +
           (werror ? Count(FindingState::kNew, Severity::kWarning) : 0);
  }
  std::size_t CrossedGates() const {
    return static_cast<std::size_t>(std::count_if(
        probabilities.begin(), probabilities.end(),
        [](const ProbabilityChange& p) { return p.crossed != ProbabilityChange::Gate::kNone; }));
  }
  /// Exit 1: the change adds a failing finding or crosses a gate.
  bool failed() const { return FailingNewFindings() > 0 || CrossedGates() > 0; }
};

/// Compares BASE and HEAD without a workcell's kinematics. Never throws on bad input: the
/// result's `problem` says why it did not compare.
DiffResult RunDiff(const DiffOptions& options);

}  // namespace lr
