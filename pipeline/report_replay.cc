// Replay for `lightrocks report` (pipeline/report_gather.h): a simulated run turned into the steps
// of the execution view, and the clearance along each motion of the table.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "pipeline/report_gather.h"

namespace lr::report {
namespace {

constexpr std::size_t kClearanceSamples = 24;

std::array<double, 3> RpyDegrees(const Placement& p) {
  const double w = p.rotation[0], x = p.rotation[1], y = p.rotation[2], z = p.rotation[3];
  const double roll = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  constexpr double kDeg = 180 / std::numbers::pi;
  return {roll * kDeg, pitch * kDeg, yaw * kDeg};
}

html::Body BodyOf(const BodyOutline& outline) {
  static constexpr const char* kKinds[] = {"robot", "tool", "obstacle", "object", "held"};
  return {outline.name, kKinds[static_cast<int>(outline.kind)], outline.corners};
}

}  // namespace

// One traced run turned into page steps, with the layout replayed through the grasps and
// releases (the trace gives configurations and what is held, not where released objects are).
html::Trace TraceOf(const SimulationReport& report, KinematicCell& cell, const ModelSymbol& root,
                    const Program& program, const std::map<const ModelSymbol*, int>& net_index,
                    const std::string& mode, std::map<std::string, ReplayedMotion>& motions,
                    std::map<std::string, ObjectLayout>& held_layouts) {
  html::Trace trace;
  trace.root = root.qualified_name;
  trace.mode = mode;
  trace.joint_names = cell.joint_names();
  ObjectLayout layout = cell.InitialLayout();
  Joints q = cell.home().value_or(Joints(cell.dof(), 0.0));
  for (const BodyOutline& outline : cell.Outlines(q, layout)) {
    if (outline.kind == BodyOutline::Kind::kObstacle) trace.fixed.push_back(BodyOf(outline));
  }
  bool q_known = cell.home().has_value();
  for (const TraceStep& step : report.trace) {
    html::TraceStep out;
    out.time = step.time;
    out.duration = step.duration;
    out.chain = step.chain;
    out.action = step.action;
    out.call = step.call;
    out.kind = step.kind;
    out.outcome = step.outcome;
    out.held = step.held;
    out.note = step.note;
    out.joints_known = step.joints_known;
    // The diagram node of each level below the root.
    const ModelSymbol* model = &root;
    for (std::size_t level = 1; level < step.chain.size(); ++level) {
      std::pair<int, int> active{-1, -1};
      const ModelSymbol* next = nullptr;
      if (model != nullptr) {
        const auto it = net_index.find(model);
        const auto* net = std::get_if<ast::Net>(&model->file->model);
        if (it != net_index.end() && net != nullptr) {
          for (std::size_t i = 0; i < net->nodes.size(); ++i) {
            if (net->nodes[i].name.name != step.chain[level]) continue;
            active = {it->second, static_cast<int>(i) + 1};
            const auto& node_models = program.info(model).node_models;
            next = i < node_models.size() ? node_models[i] : nullptr;
          }
        }
      }
      out.active.push_back(active);
      model = next;
    }
    std::string path;
    for (std::size_t c = 1; c < step.chain.size(); ++c) path += (c > 1 ? "/" : "") + step.chain[c];
    if (step.joints_known) {
      if (q_known && (step.kind == "ptp" || step.kind == "lin" || step.kind == "compliant")) {
        motions.emplace(path, ReplayedMotion{q, step.q, layout, step.kind});
      }
      q = step.q;
      q_known = true;
      if (step.kind == "grasp" && !step.held.empty()) {
        const int object = cell.ObjectInGraspZone(q, layout);
        if (object >= 0) layout = cell.Grasp(q, object, layout);
        held_layouts.emplace(step.held, layout);
      } else if (step.kind == "release") {
        layout = cell.Release(q, layout);
      }
      for (double v : q) out.joints_deg.push_back(v * 180 / std::numbers::pi);
      out.tcp_position = step.tcp.position;
      out.tcp_rpy_deg = RpyDegrees(step.tcp);
      for (const BodyOutline& outline : cell.Outlines(q, layout)) {
        if (outline.kind != BodyOutline::Kind::kObstacle) out.bodies.push_back(BodyOf(outline));
      }
    }
    if (step.clearance) out.clearance = step.clearance->distance;
    trace.steps.push_back(std::move(out));
  }
  switch (report.end.kind) {
    case PathEnd::Kind::kOutcome:
      trace.end = "ends with `" + report.end.outcome + "`";
      break;
    case PathEnd::Kind::kCut:
      trace.end = "cut by the cycle limit";
      break;
    case PathEnd::Kind::kStopped:
      trace.end = "stopped by the run-time system";
      break;
    case PathEnd::Kind::kStuck:
      trace.end = "stuck: no transition takes the outcome";
      break;
  }
  return trace;
}

html::PoseRow PoseRowOf(const PoseRow& row) {
  html::PoseRow out;
  out.pose = row.pose;
  out.verdict = PoseVerdictText(row.verdict);
  out.joints = JointsText(row);
  if (std::isfinite(row.clearance)) out.clearance = row.clearance;
  out.closest = ClosestText(row);
  // `Verify` measures the margins only at poses it reached without collision.
  if ((row.verdict == PoseVerdict::kOk || row.verdict == PoseVerdict::kWarning) &&
      std::isfinite(row.worst_margin)) {
    out.worst_margin_deg = row.worst_margin * 180 / std::numbers::pi;
  }
  return out;
}

// The clearance along one motion of the table: on a replayed run exactly as it ran; otherwise
// between the taught poses it names, from the poses' IK solutions near `home`.
html::MotionRow MotionRowOf(const MotionRow& motion, KinematicCell& cell,
                            const std::map<std::string, ReplayedMotion>& replayed,
                            const std::map<std::string, ObjectLayout>& held_layouts) {
  html::MotionRow row;
  row.where = motion.where;
  row.from = motion.from;
  row.to = motion.to;
  row.kind = MotionKindText(motion.kind);
  row.verdict = MotionVerdictText(motion);
  row.held = motion.held;
  row.duration = motion.duration;
  const bool lin = motion.kind == MotionKind::kLin;
  const std::optional<PoseId> from_pose = cell.FindPose(motion.from);
  const std::optional<PoseId> to_pose = cell.FindPose(motion.to);
  const bool from_usable = from_pose && cell.HasPose(*from_pose);
  const bool to_usable = to_pose && cell.HasPose(*to_pose);
  std::vector<Joints> path;
  ObjectLayout layout;
  if (auto it = replayed.find(row.where); it != replayed.end() && it->second.kind == row.kind) {
    layout = it->second.layout;
    if (lin && to_usable) {
      path = cell.Lin(it->second.q0, *to_pose, layout).path;
      path.insert(path.begin(), it->second.q0);
    } else {
      path = {it->second.q0, it->second.q1};
    }
    row.profile_source = motion.kind == MotionKind::kCompliant
                             ? "replayed run (joint-space interpolation of the compliant motion)"
                             : "replayed run";
  } else if (motion.kind != MotionKind::kCompliant && from_usable && to_usable) {
    layout = cell.InitialLayout();
    if (!row.held.empty()) {
      auto held = held_layouts.find(row.held);
      if (held == held_layouts.end()) {
        row.profile_source = "not sampled: no replayed run grasps `" + row.held + "`";
        return row;
      }
      layout = held->second;
    }
    const Joints home = cell.home().value_or(Joints(cell.dof(), 0.0));
    const KinematicCell::PoseSolution from = cell.Solve(*from_pose, home, layout);
    if (!from.reachable) {
      row.profile_source = "not sampled: `" + row.from + "` is not reachable";
      return row;
    }
    if (lin) {
      path = cell.Lin(from.q, *to_pose, layout).path;
      path.insert(path.begin(), from.q);
    } else {
      const KinematicCell::PoseSolution to = cell.Solve(*to_pose, from.q, layout);
      if (!to.reachable) {
        row.profile_source = "not sampled: `" + row.to + "` is not reachable";
        return row;
      }
      path = {from.q, to.q};
    }
    row.profile_source = "from the taught poses (IK near `home`)";
  } else {
    row.profile_source = "not sampled: not on a replayed run";
    return row;
  }
  double least = 1e300;
  for (const ClearanceSample& s : cell.ClearanceAlong(path, layout, kClearanceSamples)) {
    row.profile.push_back({s.fraction, s.clearance.distance, s.clearance.in_collision});
    if (s.clearance.distance < least) {
      least = s.clearance.distance;
      row.closest = s.clearance.body_a.empty() ? std::string()
                                               : s.clearance.body_a + " – " + s.clearance.body_b;
    }
  }
  if (!row.profile.empty()) row.min_clearance = least;
  return row;
}

}  // namespace lr::report
