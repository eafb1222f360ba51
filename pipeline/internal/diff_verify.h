#pragma once
// `diff --workcell`: one version verified as `lightrocks verify` verifies its paths (the taught
// poses and bindings of the requested models, every motion on every path of each simulation
// root), on the version's own check run, with each root's results kept apart so that HEAD can
// take BASE's for a root the change provably does not affect instead of simulating it again.
// Not for other phases: pipeline/diff_kinematic.h is the entry.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pipeline/internal/diff_session.h"
#include "verification/verify.h"
#include "verification/verify_options.h"

namespace lr::internal {

/// What the simulation of one root found.
struct RootVerification {
  const ModelSymbol* root = nullptr;
  std::vector<MotionRow> motions;
  /// SimulationReport::action_durations: per instance path below the root, total s and runs.
  std::map<std::string, std::pair<double, std::uint64_t>> action_durations;
  /// Its findings as the simulation reported them (default severities), spans into the
  /// version's sources.
  std::vector<Diagnostic> findings;
  bool reused = false;  // taken from BASE's verification
};

struct VersionVerification {
  bool verified = false;  // the workcell's cell was built
  std::vector<PoseRow> poses;
  std::vector<RootVerification> roots;  // in SimulationRoots order
  std::size_t simulated = 0, reused = 0;

  /// Mean s per action instance by `Root/instance/path`, as `analyze --workcell` measures them.
  std::map<std::string, double> Durations() const;
  const RootVerification* RootNamed(const std::string& qualified_name) const;
};

/// For a root of HEAD, BASE's results that stand for its simulation, or null to simulate it.
using ReuseFor = std::function<const RootVerification*(const ModelSymbol& root)>;

/// Verifies the requested models of `side` in its workcell (nothing without one) and adds the
/// kinematic findings to its run. `reuse` (may be empty) names BASE results for HEAD's roots;
/// their findings are moved from `from`'s sources into the side's by path below each tree's top.
VersionVerification VerifyVersion(DiffSide& side, const VerifyOptions& verify, int max_cycles,
                                  const ReuseFor& reuse = {}, const DiffSide* from = nullptr);

}  // namespace lr::internal
