#include "lsp/pose_verdict.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "verification/kinematic_cell.h"

namespace lr::lsp {
namespace {

// The one cell kept: editors hover the poses of the workcell they work on.
struct CachedCell {
  std::string key;  // the workcell's path and text
  std::shared_ptr<const ast::ModelFile> tree;  // the cell points into it
  SourceManager sources;  // the robot files the cell read (their findings are the check's)
  std::unique_ptr<KinematicCell> cell;
  std::map<std::string, std::string> verdicts;
};

std::mutex cache_mutex;
std::unique_ptr<CachedCell> cache;

std::string Describe(KinematicCell& cell, const std::string& pose) {
  if (!cell.HasPose(pose)) return {};
  if (cell.PoseFailed(pose)) return "IK: **not usable** (the workcell's finding at the pose says why)";
  const Joints from = cell.home().value_or(Joints(cell.dof(), 0.0));
  const KinematicCell::PoseSolution solution = cell.Solve(pose, from, cell.InitialLayout());
  if (!solution.reachable) return "IK: **unreachable**" + (solution.why.empty() ? "" : ": " + solution.why);
  std::string out = std::string("IK: reachable, ") +
                    (solution.collision_free ? "collision-free" : "**in collision**") +
                    (cell.home() ? " (solved from `home`)" : " (solved from zero joints)") +
                    "\n\nJoints: " + KinematicCell::Degrees(solution.q);
  const std::vector<KinematicCell::TightJoint> tight = cell.TightJoints(solution.q);
  for (const KinematicCell::TightJoint& joint : tight) {
    char line[160];
    std::snprintf(line, sizeof line, "\n\n`%s` is %.1f° from its limit", joint.joint.c_str(),
                  joint.margin * 180 / M_PI);
    out += line;
  }
  return out;
}

}  // namespace

std::string PoseVerdict(const Snapshot& snapshot, std::size_t file_index, const std::string& pose,
                        const std::vector<std::string>& roots) {
  if (snapshot.run == nullptr || file_index >= snapshot.run->models.files.size()) return {};
  const LoadedFile& file = snapshot.run->models.files[file_index];
  // The workcell as the check resolved it (Program::workcells): the cell is built from that.
  const ModelSymbol* symbol =
      snapshot.run->symbols ? snapshot.run->symbols->ModelOfFile(file_index) : nullptr;
  if (symbol == nullptr || snapshot.run->program == nullptr) return {};
  const auto workcell = snapshot.run->program->workcells.find(symbol);
  if (workcell == snapshot.run->program->workcells.end()) return {};
  const std::string key = SourceOverlays::Key(file.display_path) + '\n' +
                          std::string(snapshot.run->models.sources.file(file.id).text());
  std::lock_guard<std::mutex> lock(cache_mutex);
  if (cache == nullptr || cache->key != key) {
    cache = std::make_unique<CachedCell>();
    cache->key = key;
    cache->tree = file.ast;
    VerifyOptions options;
    options.model_roots = roots;
    options.model_roots.push_back(std::filesystem::path(file.display_path).parent_path().string());
    DiagnosticSink findings;  // the check reports the workcell's problems
    cache->cell = KinematicCell::Build(workcell->second, cache->sources, findings, options);
  }
  if (!cache->cell->usable()) return {};
  auto [it, inserted] = cache->verdicts.try_emplace(pose);
  if (inserted) it->second = Describe(*cache->cell, pose);
  return it->second;
}

}  // namespace lr::lsp
