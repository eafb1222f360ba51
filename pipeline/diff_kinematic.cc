// `diff --workcell`: the kinematic comparison. Each version is verified by RunVerification
// (pipeline/kinematic.h) with only the files of the nets the change reaches requested, so that
// its taught poses and the motions of its simulated paths are those the change can affect; the
// findings of that verification join the version's check findings before they are matched.
#include "pipeline/diff_kinematic.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "pipeline/internal/diff_session.h"
#include "pipeline/kinematic.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
using internal::DiffSession;
using internal::DiffSide;

// Every `@pose` an expression names.
void PosesIn(const ast::Expr* expr, std::set<std::string>& out) {
  if (expr == nullptr) return;
  std::visit(
      [&](const auto& node) {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<T, ast::PoseRef>) {
          out.insert(node.name.name);
        } else if constexpr (std::is_same_v<T, ast::MemberExpr>) {
          PosesIn(node.base.get(), out);
          for (const ast::ExprPtr& argument : node.arguments) PosesIn(argument.get(), out);
        } else if constexpr (std::is_same_v<T, ast::UnaryExpr>) {
          PosesIn(node.operand.get(), out);
        } else if constexpr (std::is_same_v<T, ast::BinaryExpr>) {
          PosesIn(node.lhs.get(), out);
          PosesIn(node.rhs.get(), out);
        }
      },
      expr->node);
}

std::set<std::string> PosesOf(const ModelSymbol& model) {
  std::set<std::string> poses;
  auto parameters = [&](const ast::ParameterBlock& block) {
    for (const ast::ParameterDecl& p : block.parameters) PosesIn(p.default_value.get(), poses);
  };
  if (const auto* action = std::get_if<ast::Action>(&model.file->model)) {
    parameters(action->parameters);
    for (const ast::Statement& s : action->execution) PosesIn(s.expr.get(), poses);
    for (const ast::EntryRule& rule : action->entries) PosesIn(rule.condition.get(), poses);
    for (const ast::ExitRule& rule : action->exits) PosesIn(rule.condition.get(), poses);
  } else if (const auto* net = std::get_if<ast::Net>(&model.file->model)) {
    parameters(net->parameters);
    for (const ast::Transition& t : net->transitions) {
      for (const ast::Assignment& a : t.assignments) PosesIn(a.value.get(), poses);
    }
  }
  return poses;
}

// A workcell as far as a change of it matters: each taught pose's text, the text of everything
// else (robot, tool, bodies, pairs, bindings), and the files it reads, root-relative.
struct CellText {
  bool present = false;
  std::map<std::string, std::string> poses;
  std::string rest;
  std::set<std::string> files;
};

std::string Collapsed(std::string_view text) {
  std::string out;
  bool space = false;
  for (const char c : text) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += c;
  }
  return out;
}

CellText CellTextOf(const DiffSide& side) {
  CellText cell;
  if (side.workcell.empty()) return cell;
  const ModelSymbol* model = FindWorkcell(*side.run, side.workcell);
  if (model == nullptr) return cell;
  const auto* workcell = std::get_if<ast::Workcell>(&model->file->model);
  if (workcell == nullptr) return cell;
  cell.present = true;
  const SourceFile& source = side.run->models.sources.file(model->file->file);
  const fs::path folder = fs::path(side.workcell).parent_path();
  auto file = [&](const std::string& written) {
    cell.files.insert((folder / written)
                          .lexically_normal()
                          .lexically_relative(side.tree->root())
                          .generic_string());
  };
  for (const ast::WorkcellItem& item : workcell->items) {
    const std::string text =
        Collapsed(source.text().substr(item.span.begin, item.span.end - item.span.begin));
    if (const auto* pose = std::get_if<ast::PoseItem>(&item.item)) {
      cell.poses[pose->name.name] = text;
      continue;
    }
    cell.rest += text + "\n";
    if (const auto* robot = std::get_if<ast::RobotItem>(&item.item)) {
      file(robot->urdf.value);
      if (robot->srdf) file(robot->srdf->value);
    } else if (const auto* tool = std::get_if<ast::ToolItem>(&item.item)) {
      file(tool->urdf.value);
    } else if (const auto* shape = std::get_if<ast::ShapeItem>(&item.item)) {
      if (shape->kind == ast::ShapeKind::kMesh) file(shape->file.value);
    }
  }
  return cell;
}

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
  std::string from;  // the start of the row that gave the verdict
};

// What one version's verification found for the reached nets. A motion is known by its action
// instance and its target: its start (a pose name, or `?` where a blocked pose before it left it
// unknown) is what a moved pose changes.
struct Verified {
  std::map<std::string, KinematicVerdict> poses;
  std::map<std::pair<std::string, std::string>, MotionVerdictOf> motions;
};

// Verifies `nets` of `side` and adds the kinematic findings to its run.
Verified VerifyReached(DiffSide& side, const std::set<const ModelSymbol*>& nets,
                       const VerifyOptions& verify, int max_cycles) {
  Verified verified;
  if (side.workcell.empty() || nets.empty()) return verified;
  KinematicOptions options;
  options.check = side.check;
  options.check.paths.clear();
  std::set<std::string> paths;
  for (const ModelSymbol* net : nets) {
    paths.insert(side.run->models.files[net->file_index].display_path);
  }
  options.check.paths.assign(paths.begin(), paths.end());
  if (options.check.roots.empty()) options.check.roots = side.run->models.roots;
  options.verify = verify;
  options.verify.model_roots = options.check.roots;
  options.sim.max_cycles = max_cycles;
  KinematicResult k = RunVerification(options);
  if (!k.ok() || k.run == nullptr) return verified;
  for (const PoseRow& row : k.report.poses) verified.poses.emplace(row.pose, VerdictOf(row));
  for (const MotionRow& row : k.report.motions) {
    MotionVerdictOf& motion = verified.motions[{row.where, row.to}];
    if (Rank(VerdictOf(row)) > Rank(motion.verdict)) motion = {VerdictOf(row), row.from};
  }
  // The kinematic findings (LR6xx), their spans moved into the version's own sources by path.
  SourceManager& sources = side.run->models.sources;
  std::map<std::string, FileId> by_path;
  for (FileId id = 0; id < sources.size(); ++id) by_path.emplace(sources.file(id).path(), id);
  std::map<FileId, FileId> moved;
  auto move = [&](Span span) {
    if (!span.valid()) return span;
    auto [it, inserted] = moved.try_emplace(span.file);
    if (inserted) {
      const SourceFile& file = k.run->models.sources.file(span.file);
      auto known = by_path.find(file.path());
      it->second = known != by_path.end() ? known->second
                                          : sources.Add(file.path(), std::string(file.text()));
    }
    span.file = it->second;
    return span;
  };
  for (Diagnostic d : k.run->diagnostics) {
    if (!Info(d.code).name.starts_with("LR6")) continue;  // the check's are in the run already
    d.span = move(d.span);
    for (DiagnosticNote& note : d.notes) note.span = move(note.span);
    for (WitnessStep& step : d.witness) step.span = move(step.span);
    if (d.fix) d.fix->span = move(d.fix->span);
    side.run->diagnostics.push_back(std::move(d));
  }
  SortDiagnostics(side.run->diagnostics, sources);
  return verified;
}

// The nets whose verification the change can affect, in one version: those the change reaches,
// those that use a taught pose whose definition changed, and all of them when the cell did.
std::set<const ModelSymbol*> KinematicNets(const DiffSide& side,
                                           const std::set<const ModelSymbol*>& reached,
                                           const std::set<std::string>& changed_poses,
                                           bool cell_changed) {
  std::set<const ModelSymbol*> seeds;
  for (const ModelSymbol& model : side.run->symbols->models()) {
    if (cell_changed && internal::IsNet(model.kind)) seeds.insert(&model);
    if (reached.contains(&model)) seeds.insert(&model);
    if (changed_poses.empty()) continue;
    for (const std::string& pose : PosesOf(model)) {
      if (changed_poses.contains(pose)) seeds.insert(&model);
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

void CompareKinematics(DiffSession& session, const VerifyOptions& verify, int max_cycles) {
  const CellText before = CellTextOf(session.base);
  const CellText after = CellTextOf(session.head);
  std::set<std::string> changed_poses;
  for (const auto& [pose, text] : before.poses) {
    auto it = after.poses.find(pose);
    if (it == after.poses.end() || it->second != text) changed_poses.insert(pose);
  }
  for (const auto& [pose, text] : after.poses) {
    if (!before.poses.contains(pose)) changed_poses.insert(pose);
  }
  bool cell_changed =
      before.present != after.present || before.rest != after.rest || before.files != after.files;
  for (const std::string& file : after.files) {
    if (session.base.tree->ReadFile(file) != session.head.tree->ReadFile(file)) cell_changed = true;
  }
  const auto base_nets =
      KinematicNets(session.base, session.reached_base, changed_poses, cell_changed);
  const auto head_nets =
      KinematicNets(session.head, session.reached_head, changed_poses, cell_changed);
  const Verified b = VerifyReached(session.base, base_nets, verify, max_cycles);
  const Verified a = VerifyReached(session.head, head_nets, verify, max_cycles);
  DiffResult& result = session.result;
  result.kinematic = true;
  // The nets a changed taught pose or cell reaches belong to the blast radius too.
  const ModelSymbol* workcell = session.head.workcell.empty()
                                    ? nullptr
                                    : FindWorkcell(*session.head.run, session.head.workcell);
  if (workcell != nullptr && (!changed_poses.empty() || cell_changed)) {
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
  std::set<std::string> poses;
  for (const auto& [pose, verdict] : b.poses) poses.insert(pose);
  for (const auto& [pose, verdict] : a.poses) poses.insert(pose);
  auto verdict_in = [](const auto& map, const auto& key) {
    auto it = map.find(key);
    return it == map.end() ? KinematicVerdict::kNotChecked : it->second;
  };
  for (const std::string& pose : poses) {
    const KinematicVerdict was = verdict_in(b.poses, pose);
    const KinematicVerdict is = verdict_in(a.poses, pose);
    // A pose only one version checked (the change reached its users in one only) has no verdict
    // to compare with.
    if (was != is && was != KinematicVerdict::kNotChecked && is != KinematicVerdict::kNotChecked) {
      result.poses.push_back({pose, was, is});
    }
  }
  std::set<std::pair<std::string, std::string>> motions;
  for (const auto& [key, motion] : b.motions) motions.insert(key);
  for (const auto& [key, motion] : a.motions) motions.insert(key);
  for (const auto& key : motions) {
    auto was = b.motions.find(key);
    auto is = a.motions.find(key);
    const MotionVerdictOf none;
    const MotionVerdictOf& before = was == b.motions.end() ? none : was->second;
    const MotionVerdictOf& after = is == a.motions.end() ? none : is->second;
    if (before.verdict == after.verdict) continue;
    result.motions.push_back({key.first, after.from.empty() ? before.from : after.from, key.second,
                              before.verdict, after.verdict});
  }
}

}  // namespace

DiffResult RunKinematicDiff(const DiffOptions& options, const VerifyOptions& verify,
                            int max_cycles) {
  internal::DiffSession session;
  if (internal::OpenVersions(options, true, session)) {
    internal::CompareModels(session);
    internal::CompareSemantics(session);
    CompareKinematics(session, verify, max_cycles);
    internal::CompareFindings(session);
  }
  return std::move(session.result);
}

}  // namespace lr
