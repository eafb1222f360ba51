#include "sim/trace.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "sim/internal/single_run.h"

namespace lr {
namespace {

std::string EndText(const PathEnd& end) {
  switch (end.kind) {
    case PathEnd::Kind::kOutcome: return "finished with `" + end.outcome + "`";
    case PathEnd::Kind::kCut: return "cut by the cycle limit";
    case PathEnd::Kind::kStopped: return "stopped";
    case PathEnd::Kind::kStuck: return "stuck: no transition takes the outcome";
  }
  return "";
}

std::string EndKind(const PathEnd::Kind kind) {
  switch (kind) {
    case PathEnd::Kind::kOutcome: return "outcome";
    case PathEnd::Kind::kCut: return "cut";
    case PathEnd::Kind::kStopped: return "stopped";
    case PathEnd::Kind::kStuck: return "stuck";
  }
  return "";
}

// Rounded so that traces compare across machines: 1e-9 of SI units is far below any tolerance.
double Round(double value) { return std::round(value * 1e9) / 1e9 + 0.0; }

}  // namespace

std::string RenderTrace(const SimulationReport& report) {
  std::string out;
  char buffer[512];
  for (const TraceStep& step : report.trace) {
    std::snprintf(buffer, sizeof buffer, "%8.2f s  %-40s %-22s -> %s", step.time,
                  sim::JoinPath(step.chain).c_str(), step.call.c_str(),
                  step.outcome.empty() ? "(none)" : step.outcome.c_str());
    out += buffer;
    if (!step.held.empty()) out += "  [holding " + step.held + "]";
    if (step.clearance && !step.clearance->in_collision) {
      std::snprintf(buffer, sizeof buffer, "  clearance %.1f mm", step.clearance->distance * 1000);
      out += buffer;
    }
    if (!step.note.empty()) out += "  (" + step.note + ")";
    out += "\n";
  }
  out += "run " + EndText(report.end);
  if (report.min_cycle) {
    std::snprintf(buffer, sizeof buffer, " after %.2f s", *report.min_cycle);
    out += buffer;
  }
  out += "\n";
  return out;
}

std::string TraceJsonLines(const SimulationReport& report,
                           const std::vector<std::string>& joint_names) {
  using nlohmann::ordered_json;
  std::string out;
  ordered_json header;
  header["kind"] = "header";
  header["format"] = "lightrocks-trace";
  header["version"] = 1;
  header["model"] = report.root;
  header["joints"] = joint_names;
  out += header.dump() + "\n";
  for (std::size_t s = 0; s < report.trace.size(); ++s) {
    const TraceStep& step = report.trace[s];
    ordered_json line;
    line["kind"] = "step";
    line["step"] = s;
    line["time"] = Round(step.time);
    line["chain"] = step.chain;
    line["action"] = step.action;
    line["call"] = step.call;
    line["motion"] = step.kind;
    line["outcome"] = step.outcome.empty() ? ordered_json() : ordered_json(step.outcome);
    line["duration"] = Round(step.duration);
    if (step.joints_known) {
      ordered_json q = ordered_json::array();
      for (double v : step.q) q.push_back(Round(v));
      line["joints"] = q;
      line["tcp"] = {{"position", {Round(step.tcp.position[0]), Round(step.tcp.position[1]),
                                   Round(step.tcp.position[2])}},
                     {"quaternion", {Round(step.tcp.rotation[0]), Round(step.tcp.rotation[1]),
                                     Round(step.tcp.rotation[2]), Round(step.tcp.rotation[3])}}};
    } else {
      line["joints"] = nullptr;
      line["tcp"] = nullptr;
    }
    line["held"] = step.held.empty() ? ordered_json() : ordered_json(step.held);
    if (step.clearance) {
      line["clearance"] = {{"distance", Round(step.clearance->distance)},
                           {"in_collision", step.clearance->in_collision},
                           {"between", {step.clearance->body_a, step.clearance->body_b}}};
    } else {
      line["clearance"] = nullptr;
    }
    if (!step.note.empty()) line["note"] = step.note;
    out += line.dump() + "\n";
  }
  ordered_json end;
  end["kind"] = "end";
  end["end"] = EndKind(report.end.kind);
  end["outcome"] = report.end.outcome.empty() ? ordered_json() : ordered_json(report.end.outcome);
  end["time"] = report.min_cycle ? ordered_json(Round(*report.min_cycle)) : ordered_json();
  out += end.dump() + "\n";
  return out;
}

}  // namespace lr
