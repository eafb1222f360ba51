#include "reports/kinematic_tables.h"

#include <cmath>
#include <cstdio>

namespace lr {

std::string_view PoseVerdictText(PoseVerdict verdict) {
  switch (verdict) {
    case PoseVerdict::kOk: return "ok";
    case PoseVerdict::kWarning: return "warning";
    case PoseVerdict::kUnreachable: return "unreachable";
    case PoseVerdict::kOutsideJointLimits: return "outside joint limits";
    case PoseVerdict::kCollides: return "collides";
  }
  return "?";
}

std::string SolvedFromText(const PoseRow& row) {
  switch (row.solved_from) {
    case PoseSource::kNone: return "";
    case PoseSource::kTaughtJoints: return "taught joints";
    case PoseSource::kSrdfGroupState: return "SRDF group state";
    case PoseSource::kIkNear: return "IK near " + KinematicCell::Degrees(row.near);
    case PoseSource::kIkFromHome: return "IK from `home`";
    case PoseSource::kIkFromZeroJoints: return "IK from zero joints";
  }
  return "";
}

std::string JointsText(const PoseRow& row) {
  return row.q.empty() ? std::string() : KinematicCell::Degrees(row.q);
}

std::string ClosestText(const PoseRow& row) {
  return row.closest ? row.closest->first + " – " + row.closest->second : std::string();
}

std::string_view MotionKindText(MotionKind kind) {
  switch (kind) {
    case MotionKind::kPtp: return "ptp";
    case MotionKind::kLin: return "lin";
    case MotionKind::kCompliant: return "compliant";
  }
  return "?";
}

namespace {

std::string_view UncheckedText(UncheckedReason reason) {
  switch (reason) {
    case UncheckedReason::kStartUnknown:
      return "not checked: the configuration before it is not known";
    case UncheckedReason::kTargetUnusable: return "not checked: the target pose cannot be used";
    case UncheckedReason::kTargetUnknown: return "not checked: the target is not known on this path";
    case UncheckedReason::kTargetInCollision: return "not checked: the target pose is in collision";
    case UncheckedReason::kTargetUnreachable: return "not checked: the target pose is unreachable";
  }
  return "not checked";
}

}  // namespace

std::string MotionVerdictText(const MotionRow& row) {
  switch (row.verdict) {
    case MotionVerdict::kOk: return "ok";
    case MotionVerdict::kCollides: return "collides";
    case MotionVerdict::kStopped: return "stopped by " + row.stop_reason;
    case MotionVerdict::kDetourFound: return "collides (detour found)";
    case MotionVerdict::kNoPath: return "no path";
    case MotionVerdict::kSingular: return "singular";
    case MotionVerdict::kLeavesWorkspace: return "leaves workspace";
    case MotionVerdict::kNotChecked: return std::string(UncheckedText(row.unchecked));
  }
  return "?";
}

std::string RenderVerifyTables(const VerifyReport& report) {
  std::string out =
      "\n| pose | verdict | joints | solved from | min clearance | closest bodies |\n"
      "|---|---|---|---|---:|---|\n";
  char buffer[64];
  for (const PoseRow& row : report.poses) {
    if (row.verdict == PoseVerdict::kCollides) {
      std::snprintf(buffer, sizeof buffer, "%.1f mm deep", row.penetration * 1000);
    } else if (std::isfinite(row.clearance)) {
      std::snprintf(buffer, sizeof buffer, "%.1f mm", row.clearance * 1000);
    } else {
      std::snprintf(buffer, sizeof buffer, "-");
    }
    out += "| " + row.pose + " | " + std::string(PoseVerdictText(row.verdict)) + " | " +
           JointsText(row) + " | " + SolvedFromText(row) + " | " + buffer + " | " +
           ClosestText(row) + " |\n";
  }
  out += "\n| action | from | to | kind | holding | verdict | states checked | duration |\n"
         "|---|---|---|---|---|---|---:|---:|\n";
  for (const MotionRow& row : report.motions) {
    std::snprintf(buffer, sizeof buffer, "%.2f s", row.duration);
    out += "| " + row.where + " | " + row.from + " | " + row.to + " | " +
           std::string(MotionKindText(row.kind)) + " | " + (row.held.empty() ? "-" : row.held) +
           " | " + MotionVerdictText(row) + " | " + std::to_string(row.samples) + " | " + buffer +
           " |\n";
  }
  if (!report.method.empty()) out += "\nmotions: " + report.method + "\n";
  return out;
}

std::string RenderSimulationTable(const std::vector<SimulationReport>& reports) {
  if (reports.empty()) return {};
  std::string out =
      "\n| simulated | outcomes reached | paths | cut by K | stopped | states | motions checked | "
      "cycle time min | cycle time max |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  char buffer[64];
  for (const SimulationReport& r : reports) {
    std::string outcomes;
    for (const std::string& o : r.outcomes) outcomes += (outcomes.empty() ? "" : ", ") + o;
    out += "| " + r.root + " | " + (outcomes.empty() ? "-" : outcomes) + " | " +
           std::to_string(r.paths) + " | " + std::to_string(r.cut_paths) + " | " +
           std::to_string(r.stopped_paths) + " | " + std::to_string(r.states) + " | " +
           std::to_string(r.motions_checked);
    for (const std::optional<double>& t : {r.min_cycle, r.max_cycle}) {
      if (t) {
        std::snprintf(buffer, sizeof buffer, " | %.2f s", *t);
        out += buffer;
      } else {
        out += " | -";
      }
    }
    out += " |\n";
  }
  return out;
}

}  // namespace lr
