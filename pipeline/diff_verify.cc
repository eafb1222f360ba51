// `diff --workcell`: one version verified. The steps are RunVerification's (pipeline/kinematic.h)
// on the run the diff checked already — the cell built once, the taught poses and bindings of the
// requested models, every simulation root — so that the result is `lightrocks verify`'s for the
// version's paths, but each root is simulated with a sink of its own: its motions, durations and
// findings are its own, and HEAD can take them over from BASE.
#include "pipeline/internal/diff_verify.h"

#include <filesystem>
#include <memory>
#include <optional>

#include "sim/program_cell.h"
#include "sim/simulation.h"

namespace lr::internal {
namespace {

namespace fs = std::filesystem;

// Moves findings of BASE's run into HEAD's sources: each file by its path below the version's
// top (outside it by its path), added with BASE's text when HEAD has not loaded it. Only called
// for roots whose models and robot files are provably the same in both; the workcell's text may
// still differ (a taught pose the root does not name moved), and a finding pointing into a file
// whose text differs cannot be moved: nullopt, and the root is simulated again.
class SpanMover {
 public:
  SpanMover(const DiffSide& from, DiffSide& to) : from_(from), to_(to) {
    const SourceManager& sources = to_.run->models.sources;
    for (FileId id = 0; id < sources.size(); ++id) by_path_.emplace(sources.file(id).path(), id);
  }

  std::optional<Diagnostic> Move(Diagnostic d) {
    bool ok = Move(d.span);
    for (DiagnosticNote& note : d.notes) ok = ok && Move(note.span);
    for (WitnessStep& step : d.witness) ok = ok && Move(step.span);
    if (d.fix) ok = ok && Move(d.fix->span);
    if (!ok) return std::nullopt;
    return d;
  }

 private:
  // Its file in HEAD's sources, or nullopt when HEAD's text of that file differs.
  std::optional<FileId> FileIn(FileId base_file) {
    auto [it, inserted] = moved_.try_emplace(base_file);
    if (!inserted) return it->second;
    const SourceFile& file = from_.run->models.sources.file(base_file);
    const fs::path inside = fs::path(file.path()).lexically_relative(from_.tree->top());
    const std::string path = !inside.empty() && *inside.begin() != ".."
                                 ? (fs::path(to_.tree->top()) / inside).generic_string()
                                 : file.path();
    SourceManager& sources = to_.run->models.sources;
    if (auto known = by_path_.find(path); known != by_path_.end()) {
      if (sources.file(known->second).text() == file.text()) it->second = known->second;
    } else {
      it->second = sources.Add(path, std::string(file.text()));
      by_path_.emplace(path, *it->second);
    }
    return it->second;
  }

  bool Move(Span& span) {
    if (!span.valid()) return true;
    const std::optional<FileId> file = FileIn(span.file);
    if (!file) return false;
    span.file = *file;
    return true;
  }

  const DiffSide& from_;
  DiffSide& to_;
  std::map<std::string, FileId> by_path_;
  std::map<FileId, std::optional<FileId>> moved_;
};

}  // namespace

std::map<std::string, double> VersionVerification::Durations() const {
  // As SimulatedActionDurations (pipeline/kinematic.h) keys them: the root's simple name, then
  // the instance path below it.
  std::map<std::string, double> durations;
  for (const RootVerification& root : roots) {
    for (const auto& [path, measured] : root.action_durations) {
      if (measured.second > 0) {
        durations[root.root->name + "/" + path] =
            measured.first / static_cast<double>(measured.second);
      }
    }
  }
  return durations;
}

const RootVerification* VersionVerification::RootNamed(const std::string& qualified_name) const {
  for (const RootVerification& root : roots) {
    if (root.root->qualified_name == qualified_name) return &root;
  }
  return nullptr;
}

VersionVerification VerifyVersion(DiffSide& side, const VerifyOptions& verify, int max_cycles,
                                  const ReuseFor& reuse, const DiffSide* from) {
  VersionVerification out;
  if (side.workcell.empty()) return out;
  CheckRun& run = *side.run;
  const ModelSymbol* workcell = FindWorkcell(run, side.workcell);
  // A workcell that did not resolve (its errors are the check's findings) builds no cell.
  if (workcell == nullptr || !run.program->workcells.contains(workcell)) return out;
  // As `verify` requests them: the requested files and the workcell; the robot files the cell
  // reads are added to the sources as it reads them.
  std::vector<bool> requested(run.models.sources.size(), false);
  for (const LoadedFile& file : run.models.files) requested[file.id] = file.requested;
  requested[run.models.files[workcell->file_index].id] = true;
  DiagnosticSink sink(side.check.error_limit);
  std::unique_ptr<KinematicCell> cell =
      BuildKinematicCell(*run.program, *workcell, run.models.sources, sink, verify);
  requested.resize(run.models.sources.size(), false);
  VerifyReport report = Verify(*run.program, *cell, requested, sink);
  out.verified = true;
  out.poses = std::move(report.poses);
  std::vector<Diagnostic> findings = sink.Take();
  if (cell->usable()) {
    SimOptions sim;
    sim.max_cycles = std::max(1, max_cycles);
    std::optional<SpanMover> mover;
    for (const ModelSymbol* root : SimulationRoots(*run.program, requested)) {
      RootVerification verified;
      verified.root = root;
      const RootVerification* base = reuse && from != nullptr ? reuse(*root) : nullptr;
      if (base != nullptr) {
        if (!mover) mover.emplace(*from, side);
        for (const Diagnostic& d : base->findings) {
          std::optional<Diagnostic> moved = mover->Move(d);
          if (!moved) {
            verified.findings.clear();
            base = nullptr;
            break;
          }
          verified.findings.push_back(std::move(*moved));
        }
      }
      if (base != nullptr) {
        verified.motions = base->motions;
        verified.action_durations = base->action_durations;
        verified.reused = true;
        ++out.reused;
      } else {
        // The error limit counts per root here, where `verify` counts it over all roots: the
        // two differ only past 100 errors in one file.
        DiagnosticSink root_sink(side.check.error_limit);
        SimulationReport simulated = Simulate(*run.program, *root, *cell, root_sink, sim);
        verified.motions = std::move(simulated.motions);
        verified.action_durations = std::move(simulated.action_durations);
        verified.findings = root_sink.Take();
        ++out.simulated;
      }
      findings.insert(findings.end(), verified.findings.begin(), verified.findings.end());
      out.roots.push_back(std::move(verified));
    }
  }
  AdoptFindings(run, std::move(findings), side.check);
  return out;
}

}  // namespace lr::internal
