// `diff --workcell`: the kinematic comparison. BASE is verified as `lightrocks verify` verifies
// its paths (pipeline/internal/diff_verify.h); HEAD too, except that a simulation root the change
// provably does not reach — the same models below it in files of the same path and text, resolved
// alike, no changed taught pose among those they name, and a workcell that is the same with every
// file it reads — takes BASE's motions, durations and findings instead of being simulated again.
// The taught poses and the motions of both are compared, the kinematic findings join each
// version's check findings before they are matched, and the simulated action durations give the
// probabilities their expected times, as `analyze --workcell` takes them.
#include "pipeline/diff_kinematic.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <tuple>

#include "pipeline/internal/diff_cell.h"
#include "pipeline/internal/diff_session.h"
#include "pipeline/internal/diff_verify.h"
#include "pipeline/kinematic.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
using internal::CellChange;
using internal::DiffSession;
using internal::DiffSide;
using internal::RootVerification;
using internal::VersionVerification;

KinematicVerdict VerdictOf(const PoseRow& row) {
  switch (row.verdict) {
    case PoseVerdict::kOk:
      return KinematicVerdict::kOk;
    case PoseVerdict::kWarning:
      return KinematicVerdict::kWarning;
    case PoseVerdict::kUnreachable:
    case PoseVerdict::kOutsideJointLimits:
      return KinematicVerdict::kUnreachable;
    case PoseVerdict::kCollides:
      return KinematicVerdict::kCollides;
  }
  return KinematicVerdict::kNotChecked;
}

KinematicVerdict VerdictOf(const MotionRow& row) {
  switch (row.verdict) {
    case MotionVerdict::kOk:
      return KinematicVerdict::kOk;
    case MotionVerdict::kCollides:
      return KinematicVerdict::kCollides;
    case MotionVerdict::kStopped:
      return KinematicVerdict::kStopped;
    case MotionVerdict::kDetourFound:
      return KinematicVerdict::kDetourFound;
    case MotionVerdict::kNoPath:
      return KinematicVerdict::kNoPath;
    case MotionVerdict::kSingular:
    case MotionVerdict::kLeavesWorkspace:
      return KinematicVerdict::kSingular;
    case MotionVerdict::kNotChecked:
      return KinematicVerdict::kUnverified;
  }
  return KinematicVerdict::kNotChecked;
}

// How bad a motion's verdict is: of the rows of one action instance and target (reached from
// different starts on different paths) the worst stands for them.
int Rank(KinematicVerdict verdict) {
  switch (verdict) {
    case KinematicVerdict::kOk:
      return 1;
    case KinematicVerdict::kStopped:
      return 2;
    case KinematicVerdict::kDetourFound:
      return 3;
    case KinematicVerdict::kUnverified:
      return 4;
    case KinematicVerdict::kSingular:
      return 5;
    case KinematicVerdict::kCollides:
      return 6;
    case KinematicVerdict::kNoPath:
      return 7;
    default:
      return 0;
  }
}

struct MotionVerdictOf {
  KinematicVerdict verdict = KinematicVerdict::kNotChecked;
  std::string from;   // the start of the row that gave the verdict
  std::string where;  // the instance path from the root, `ScrewAssembly/first/pick/descend`
};

// A motion is known by the simulated root (its qualified name: two processes may name their
// instances alike), its action instance below it and its target; its start (a pose name, or `?`
// where a blocked pose before it left it unknown) is what a moved pose changes.
using MotionKey = std::tuple<std::string, std::string, std::string>;

std::map<MotionKey, MotionVerdictOf> MotionsOf(const VersionVerification& verified) {
  std::map<MotionKey, MotionVerdictOf> motions;
  for (const RootVerification& root : verified.roots) {
    for (const MotionRow& row : root.motions) {
      MotionVerdictOf& motion = motions[{root.root->qualified_name, row.where, row.to}];
      if (Rank(VerdictOf(row)) > Rank(motion.verdict)) {
        motion = {VerdictOf(row), row.from, root.root->name + "/" + row.where};
      }
    }
  }
  return motions;
}

// The verification options of one version, as `verify` run in it sets them: meshes may come from
// its model roots and checked folders, and a `--package` folder inside the repository a revision
// was read from is that folder of the revision.
VerifyOptions VerifyOptionsFor(const DiffSide& side, const VerifyOptions& given) {
  VerifyOptions options = given;
  options.model_roots = MeshFolders(side.check);
  if (side.tree->kind() != TreeKind::kRevision) return options;
  std::error_code ec;
  const fs::path top = fs::weakly_canonical(side.tree->repository_top(), ec);
  for (auto& [name, folder] : options.packages) {
    const fs::path canonical = fs::weakly_canonical(fs::absolute(folder, ec), ec);
    const fs::path inside = canonical.lexically_relative(top);
    if (!ec && !inside.empty() && *inside.begin() != "..") {
      folder = (fs::path(side.tree->top()) / inside).lexically_normal().generic_string();
    }
  }
  return options;
}

// The nets whose verification the change can affect, in HEAD: those the change reaches, those
// that use a taught pose whose definition changed, and all of them when the cell did.
std::set<const ModelSymbol*> KinematicNets(const DiffSide& side,
                                           const std::set<const ModelSymbol*>& reached,
                                           const CellChange& change) {
  std::set<const ModelSymbol*> seeds;
  for (const ModelSymbol& model : side.run->symbols->models()) {
    if (change.cell && internal::IsNet(model.kind)) seeds.insert(&model);
    if (reached.contains(&model)) seeds.insert(&model);
    if (change.poses.empty()) continue;
    for (const std::string& pose : internal::PosesOf(model)) {
      if (change.poses.contains(pose)) seeds.insert(&model);
    }
  }
  std::set<const ModelSymbol*> nets;
  for (const ModelSymbol* model : internal::UsersClosure(side.users, seeds)) {
    if (internal::IsNet(model->kind) && side.run->models.files[model->file_index].requested) {
      nets.insert(model);
    }
  }
  return nets;
}

std::string_view TextOf(const DiffSide& side, const ModelSymbol& model) {
  return side.run->models.sources.file(side.run->models.files[model.file_index].id).text();
}

// Whether the runs of HEAD's `root` are provably those of BASE's `base_root`: every model below
// it has a BASE model of the same qualified name in a file of the same path and text, which uses
// the BASE models of what it uses (its nodes in order, its class diagrams), and none of them
// names a taught pose whose definition changed.
bool SameBelow(const DiffSession& session, const ModelSymbol& root, const ModelSymbol& base_root,
               const std::set<std::string>& changed_poses) {
  auto base_of = [&](const ModelSymbol* model) -> const ModelSymbol* {
    if (model == nullptr) return nullptr;
    auto it = session.base_of.find(model);
    return it == session.base_of.end() ? nullptr : it->second;
  };
  if (base_of(&root) != &base_root) return false;
  const Program& head = session.head.program();
  const Program& base = session.base.program();
  std::set<const ModelSymbol*> seen;
  std::vector<const ModelSymbol*> pending{&root};
  while (!pending.empty()) {
    const ModelSymbol* model = pending.back();
    pending.pop_back();
    if (!seen.insert(model).second) continue;
    const ModelSymbol* before = base_of(model);
    if (before == nullptr || before->qualified_name != model->qualified_name ||
        session.changed_head.contains(model) || session.changed_base.contains(before) ||
        session.head.relative[model->file_index] != session.base.relative[before->file_index] ||
        TextOf(session.head, *model) != TextOf(session.base, *before)) {
      return false;
    }
    const std::vector<const ModelSymbol*>& nodes = head.info(model).node_models;
    const std::vector<const ModelSymbol*>& base_nodes = base.info(before).node_models;
    if (nodes.size() != base_nodes.size()) return false;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (nodes[i] == nullptr || base_of(nodes[i]) != base_nodes[i]) return false;
    }
    const std::vector<const ModelSymbol*> used = internal::UsedModels(head, *model);
    std::vector<const ModelSymbol*> base_used = internal::UsedModels(base, *before);
    std::vector<const ModelSymbol*> mapped;
    for (const ModelSymbol* m : used) mapped.push_back(base_of(m));
    std::sort(mapped.begin(), mapped.end());
    std::sort(base_used.begin(), base_used.end());
    if (mapped != base_used) return false;
    for (const std::string& pose : internal::PosesOf(*model)) {
      if (changed_poses.contains(pose)) return false;
    }
    pending.insert(pending.end(), used.begin(), used.end());
  }
  return true;
}

void CompareKinematics(DiffSession& session, const VerifyOptions& verify, int max_cycles,
                       bool reuse) {
  const VerifyOptions base_verify = VerifyOptionsFor(session.base, verify);
  const VerifyOptions head_verify = VerifyOptionsFor(session.head, verify);
  const CellChange change = internal::CompareCells(session, base_verify, head_verify);
  const std::set<const ModelSymbol*> head_nets =
      KinematicNets(session.head, session.reached_head, change);
  const VersionVerification b = internal::VerifyVersion(session.base, base_verify, max_cycles);
  // A changed class diagram may change a type that no node-use edge leads to (an enumeration
  // a parameter has): then nothing is taken over.
  bool diagram_changed = false;
  for (const auto* changed : {&session.changed_base, &session.changed_head}) {
    for (const ModelSymbol* model : *changed) {
      if (model->kind == ast::ModelKind::kClassDiagram) diagram_changed = true;
    }
  }
  internal::ReuseFor reuse_for;
  if (reuse && !change.cell && !diagram_changed) {
    reuse_for = [&](const ModelSymbol& root) -> const RootVerification* {
      if (head_nets.contains(&root)) return nullptr;
      auto base_root = session.base_of.find(&root);
      if (base_root == session.base_of.end()) return nullptr;
      const RootVerification* found = nullptr;
      for (const RootVerification& candidate : b.roots) {
        if (candidate.root == base_root->second) found = &candidate;
      }
      if (found == nullptr || !SameBelow(session, root, *base_root->second, change.poses)) {
        return nullptr;
      }
      return found;
    };
  }
  const VersionVerification a =
      internal::VerifyVersion(session.head, head_verify, max_cycles, reuse_for, &session.base);
  DiffResult& result = session.result;
  result.kinematic = true;
  result.kinematic_roots = {b.simulated, a.simulated, a.reused};
  if (b.verified) session.durations_base = b.Durations();
  if (a.verified) session.durations_head = a.Durations();

  // The nets a changed taught pose or cell reaches belong to the blast radius too, and their
  // semantics (the expected times of simulated durations) are compared.
  const ModelSymbol* workcell = session.head.workcell.empty()
                                    ? nullptr
                                    : FindWorkcell(*session.head.run, session.head.workcell);
  if (workcell != nullptr && (!change.poses.empty() || change.cell)) {
    for (const ModelSymbol* net : head_nets) {
      if (session.reached_head.contains(net)) continue;
      result.reached.push_back({net->kind,
                                net->qualified_name,
                                {workcell->qualified_name},
                                !session.head.users.contains(net)});
    }
    std::sort(result.reached.begin(), result.reached.end(),
              [](const ReachedModel& x, const ReachedModel& y) { return x.name < y.name; });
  }
  for (const ModelSymbol* net : head_nets) {
    session.reached_head.insert(net);
    if (auto it = session.base_of.find(net); it != session.base_of.end()) {
      session.reached_base.insert(it->second);
    }
  }

  // Both versions are verified in full: a pose or motion that only one version has (a node
  // the change adds, a pose it starts to use) is `not checked` in the other.
  std::map<std::string, std::pair<KinematicVerdict, KinematicVerdict>> poses;
  for (const PoseRow& row : b.poses) poses[row.pose].first = VerdictOf(row);
  for (const PoseRow& row : a.poses) poses[row.pose].second = VerdictOf(row);
  for (const auto& [pose, verdicts] : poses) {
    if (verdicts.first != verdicts.second) {
      result.poses.push_back({pose, verdicts.first, verdicts.second});
    }
  }
  const std::map<MotionKey, MotionVerdictOf> was = MotionsOf(b);
  const std::map<MotionKey, MotionVerdictOf> is = MotionsOf(a);
  std::set<MotionKey> motions;
  for (const auto& [key, motion] : was) motions.insert(key);
  for (const auto& [key, motion] : is) motions.insert(key);
  const MotionVerdictOf none;
  for (const MotionKey& key : motions) {
    auto before_it = was.find(key);
    auto after_it = is.find(key);
    const MotionVerdictOf& before = before_it == was.end() ? none : before_it->second;
    const MotionVerdictOf& after = after_it == is.end() ? none : after_it->second;
    if (before.verdict == after.verdict) continue;
    MotionChange motion;
    motion.process = std::get<0>(key);
    motion.where = after.where.empty() ? before.where : after.where;
    motion.from = after.from.empty() ? before.from : after.from;
    motion.to = std::get<2>(key);
    motion.before = before.verdict;
    motion.after = after.verdict;
    result.motions.push_back(std::move(motion));
  }
}

}  // namespace

DiffResult RunKinematicDiff(const DiffOptions& options, const VerifyOptions& verify,
                            int max_cycles, bool reuse) {
  internal::DiffSession session;
  if (internal::OpenVersions(options, true, session)) {
    internal::CompareModels(session);
    // Before the semantics: the simulated durations give the expected times, and the nets a
    // changed taught pose reaches are compared too.
    CompareKinematics(session, verify, max_cycles, reuse);
    internal::CompareSemantics(session);
    internal::CompareFindings(session);
  }
  return std::move(session.result);
}

}  // namespace lr
