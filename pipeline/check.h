#pragma once
/// The `check` pipeline as a function, so the CLI and the tests run the same code:
/// load → symbol table → resolve → findings of the requested files, sorted.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frontend/diagnostic.h"
#include "analysis/net_analysis.h"
#include "analysis/program.h"
#include "frontend/loader.h"
#include "frontend/symbol_table.h"

namespace lr {

struct CheckOptions {
  std::vector<std::string> paths;
  std::vector<std::string> roots;
  std::string workcell;  // `--workcell FILE`: taught poses checked (LR109)
  std::uint32_t error_limit = 100;
  std::vector<std::string> exclude;  // glob patterns, see LoadOptions::exclude
  /// In-memory sources over the files (not owned; null: none), see LoadOptions::overlays.
  const SourceOverlays* overlays = nullptr;
  /// Trees of earlier checks to reuse where a file is unchanged (an editor's), see ParseCache.
  ParseCache* parse_cache = nullptr;
  /// Severity per code (lightrocks.toml `[severity]`); nullopt turns a code off.
  std::map<Code, std::optional<Severity>> severity;
};

/// Options for checking `paths` against `roots`, everything else at its default.
CheckOptions CheckOptionsFor(std::vector<std::string> paths, std::vector<std::string> roots = {},
                             std::string workcell = {});

struct CheckRun {
  ModelSet models;
  std::unique_ptr<SymbolTable> symbols;
  std::unique_ptr<Program> program;  // refers to `models`, `symbols` and `poses`
  NetAnalysis nets;                  // outcome summaries, parallel to program->infos()
  std::vector<Diagnostic> diagnostics;  // sorted, requested files only
  std::vector<IoProblem> io_problems;
  std::size_t requested_files = 0;
  /// The taught poses of the `--workcell` (null without one) and its index in models.files.
  std::unique_ptr<std::map<std::string, Span>> poses;
  std::optional<std::size_t> workcell_file;

  /// Every finding of the check in every loaded file, by the phase that made it, before the
  /// configured severities and the restriction to the requested files: what a re-check takes
  /// over for the files it does not check again (Recheck).
  struct PhaseFindings {
    std::vector<Diagnostic> load;      // syntax, file layout, unreadable files
    std::vector<Diagnostic> symbols;   // the symbol table (models defined twice)
    std::vector<Diagnostic> analysis;  // resolution, layers, types, net analyses
  };
  PhaseFindings phases;
  /// How this run was made: by Recheck from an earlier run (false: a whole check), and how many
  /// models it resolved and analysed again; for tests, benchmarks and the editor's log.
  bool incremental = false;
  std::size_t models_rechecked = 0;

  /// What a re-check did, back to the whole check it started from, so that what was derived from
  /// an earlier run (the editor's symbol index) can be updated rather than made again.
  struct RecheckStep {
    std::uint64_t from = 0;           // the id of the run re-checked
    std::vector<std::size_t> files;   // into models.files: parsed or resolved again
    std::shared_ptr<const RecheckStep> earlier;  // how run `from` was made; null: a whole check
    std::size_t depth = 1;
  };
  std::uint64_t id = 0;  // unique in the process for runs of RunCheck and Recheck; 0: neither
  std::shared_ptr<const RecheckStep> history;  // null for a whole check
  /// The files (by index into models.files) that may differ from those of run `since`, when
  /// this run was re-checked from it, directly or through others; nullopt otherwise.
  std::optional<std::vector<bool>> RecheckedSince(std::uint64_t since) const;

  bool has_fatal_io_problem() const;
  std::size_t error_count() const;
};

/// Adds the findings of a later phase (verify, simulate, analyze) to `run` with the configured
/// severities (a code turned off is dropped), sorted with the rest.
void AdoptFindings(CheckRun& run, std::vector<Diagnostic> findings, const CheckOptions& options);

/// Makes `findings` (of every loaded file, every phase) the run's diagnostics: those of the
/// requested files, with the configured severities, sorted.
void ReportRequested(CheckRun& run, std::vector<Diagnostic> findings, const CheckOptions& options);

/// A new CheckRun::id, never given before in this process.
std::uint64_t NextRunId();

/// Runs the check. Never throws on bad input; I/O problems are in `io_problems`.
std::unique_ptr<CheckRun> RunCheck(const CheckOptions& options);

/// A new text for a file of a check, by path (any form of the loaded file's path).
struct ChangedFile {
  std::string path;
  std::string text;
};

/// The check `options` describes when only the files of `changed` differ from what `previous`
/// (a check with the same options) read: byte for byte what RunCheck gives, but only the
/// changed files are parsed again, and only the models that use a changed one, directly or
/// through others, are resolved and analysed again; the rest is taken over from `previous`.
/// Falls back to RunCheck — which must then read the new texts, from `options.overlays` or the
/// disk — when the change is more than texts of loaded files can express: a file that was not
/// loaded, the workcell, a model or interface declared, renamed or removed, a package changed,
/// or an I/O problem in `previous`. `previous` stays valid and unchanged.
std::unique_ptr<CheckRun> Recheck(const CheckRun& previous, const std::vector<ChangedFile>& changed,
                                  const CheckOptions& options);

/// The one form in which a path given on the command line (`--workcell`, `simulate MODEL`) is
/// compared with the loaded files: absolute, symbolic links resolved as far as the path exists,
/// lexically normal (`./`, `..` and doubled separators gone).
std::filesystem::path CanonicalPath(const std::filesystem::path& path);

/// The index in `models.files` of the file at `path`, compared by CanonicalPath; nullopt when no
/// loaded file is there.
std::optional<std::size_t> FindLoadedFile(const ModelSet& models, const std::string& path);

/// The text of a file a run reads beside the models (a scenario, outcome statistics): from
/// `overlays` when they hold it (an editor's buffer, a test's source), else from the disk;
/// nullopt when neither has it.
std::optional<std::string> ReadSource(const SourceOverlays* overlays, const std::string& path);

/// The workcell model in the loaded file at `path` (`--workcell`), or null when that file is not
/// loaded, holds no workcell or did not parse.
const ModelSymbol* FindWorkcell(const CheckRun& run, const std::string& path);

}  // namespace lr
