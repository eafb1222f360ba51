#include "reports/html/execution_view.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "reports/html/net_diagram.h"

namespace lr::html {
namespace {

using Point = std::array<double, 2>;

double Cross(const Point& o, const Point& a, const Point& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// Andrew's monotone chain: the outline of a box seen from one side is the hull of its corners.
std::vector<Point> Hull(std::vector<Point> points) {
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Point> hull(2 * points.size());
  std::size_t k = 0;
  for (const Point& p : points) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

std::vector<Point> Projected(const Body& body, bool top) {
  std::vector<Point> points;
  for (const auto& c : body.corners) {
    // mm, rounded to 0.1 mm before the hull so that the path does not depend on noise.
    points.push_back({std::round(c[0] * 10000) / 10, -std::round(c[top ? 1 : 2] * 10000) / 10});
  }
  return Hull(std::move(points));
}

struct Bounds {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  void Add(const Body& body, bool top) {
    for (const Point& p : Projected(body, top)) {
      x0 = std::min(x0, p[0]);
      y0 = std::min(y0, p[1]);
      x1 = std::max(x1, p[0]);
      y1 = std::max(y1, p[1]);
    }
  }
  std::string ViewBox() const {
    if (x0 > x1) return "-500 -500 1000 1000";
    const double margin = 50;
    return Number(x0 - margin, 1) + " " + Number(y0 - margin, 1) + " " +
           Number(x1 - x0 + 2 * margin, 1) + " " + Number(y1 - y0 + 2 * margin, 1);
  }
};

void WriteView(HtmlWriter& out, const Trace& trace, int t, bool top) {
  Bounds bounds;
  for (const Body& body : trace.fixed) bounds.Add(body, top);
  for (const TraceStep& step : trace.steps) {
    for (const Body& body : step.bodies) bounds.Add(body, top);
  }
  const std::string which = top ? "top" : "side";
  const std::string id = which + "-" + std::to_string(t);
  out.Open("figure", {{"class", "view"}});
  out.Open("svg", {{"xmlns", "http://www.w3.org/2000/svg"},
                   {"id", id},
                   {"class", "workcell"},
                   {"viewBox", bounds.ViewBox()},
                   {"preserveAspectRatio", "xMidYMid meet"}});
  out.Open("g", {{"class", "fixed"}});
  for (const Body& body : trace.fixed) {
    out.Open("path", {{"class", "body " + body.kind}, {"d", ProjectedPath(body, top)}});
    out.Element("title", body.name);
    out.Close("path");
  }
  out.Close("g");
  out.Element("g", "", {{"class", "moving"}, {"id", id + "-moving"}});
  out.Close("svg");
  out.Element("figcaption", top ? "top view (x right, y up), mm" : "side view (x right, z up), mm");
  out.Close("figure");
}

}  // namespace

std::string ProjectedPath(const Body& body, bool top) {
  std::string d;
  for (const Point& p : Projected(body, top)) {
    d += (d.empty() ? "M" : " L") + Number(p[0], 1) + " " + Number(p[1], 1);
  }
  return d.empty() ? d : d + " Z";
}

void WriteExecutionView(HtmlWriter& out, const std::vector<Trace>& traces,
                        const std::vector<NetGraph>& nets) {
  out.Open("section", {{"id", "execution"}});
  out.Element("h2", "Execution");
  if (traces.empty()) {
    out.Element("p", "No simulation: give `--workcell FILE` to replay a run of the models.",
                {{"class", "empty"}});
    out.Close("section");
    return;
  }
  if (traces.size() > 1) {
    out.Open("p").Element("label", "simulated model: ", {{"for", "trace-select"}});
    out.Open("select", {{"id", "trace-select"}});
    for (std::size_t t = 0; t < traces.size(); ++t) {
      out.Element("option", traces[t].root, {{"value", std::to_string(t)}});
    }
    out.Close("select").Close("p");
  }
  for (std::size_t t = 0; t < traces.size(); ++t) {
    const Trace& trace = traces[t];
    const std::string n = std::to_string(t);
    const std::string last = std::to_string(trace.steps.empty() ? 0 : trace.steps.size() - 1);
    out.Open("div", {{"class", t == 0 ? "trace" : "trace hidden"},
                     {"id", "trace-" + n},
                     {"data-steps", std::to_string(trace.steps.size())}});
    out.Element("p",
                trace.root + " (" + trace.mode + "), " + std::to_string(trace.steps.size()) +
                    " steps; " + trace.end,
                {{"class", "trace-summary"}});
    out.Open("div", {{"class", "controls"}});
    out.Element("button", "play", {{"type", "button"}, {"id", "play-" + n}, {"class", "play"}});
    out.Void("input", {{"type", "range"},
                       {"id", "slider-" + n},
                       {"class", "slider"},
                       {"min", "0"},
                       {"max", last},
                       {"value", "0"},
                       {"step", "1"}});
    out.Element("span", "", {{"id", "step-label-" + n}, {"class", "step-label"}});
    out.Close("div");
    out.Open("div", {{"class", "exec-grid"}});
    out.Open("div", {{"class", "views"}});
    WriteView(out, trace, static_cast<int>(t), true);
    WriteView(out, trace, static_cast<int>(t), false);
    out.Close("div");
    out.Open("table", {{"class", "state"}, {"id", "state-" + n}});
    for (const char* field : {"action", "chain", "call", "kind", "outcome", "time", "held",
                              "clearance", "tcp", "note"}) {
      out.Open("tr").Element("th", field);
      out.Element("td", "", {{"data-field", field}});
      out.Close("tr");
    }
    for (std::size_t j = 0; j < trace.joint_names.size(); ++j) {
      out.Open("tr").Element("th", trace.joint_names[j]);
      out.Element("td", "", {{"data-joint", std::to_string(j)}});
      out.Close("tr");
    }
    out.Close("table");
    out.Close("div");
    // The diagrams of every net on this trace's chains, highlighted step by step.
    std::set<int> shown;
    for (const TraceStep& step : trace.steps) {
      for (const auto& [net, node] : step.active) {
        if (net >= 0) shown.insert(net);
      }
    }
    out.Open("div", {{"class", "exec-diagrams"}, {"id", "exec-diagrams-" + n}});
    for (int net : shown) {
      out.Open("div", {{"class", "exec-net"}, {"data-net", std::to_string(net)}});
      out.Element("h4", nets[net].kind + " " + nets[net].name);
      out.Raw(NetSvg(nets[net], net, "x" + n));
      out.Close("div");
    }
    out.Close("div");
    out.Open("ol", {{"class", "steps"}, {"start", "0"}});
    for (std::size_t s = 0; s < trace.steps.size(); ++s) {
      const TraceStep& step = trace.steps[s];
      std::string path;
      for (std::size_t c = 1; c < step.chain.size(); ++c)
        path += (c > 1 ? "/" : "") + step.chain[c];
      out.Element(
          "li", Number(step.time, 2) + " s  " + path + ":" + step.outcome,
          {{"id", "step-" + n + "-" + std::to_string(s)}, {"data-step", std::to_string(s)}});
    }
    out.Close("ol");
    out.Close("div");
  }
  out.Close("section");
}

std::string TraceDataScript(const std::vector<Trace>& traces) {
  std::string js = "var LR_TRACES = [";
  for (std::size_t t = 0; t < traces.size(); ++t) {
    const Trace& trace = traces[t];
    js += t ? ",\n" : "\n";
    js += "{\"root\":" + JsonString(trace.root) + ",\"steps\":[";
    for (std::size_t s = 0; s < trace.steps.size(); ++s) {
      const TraceStep& step = trace.steps[s];
      js += s ? ",\n" : "\n";
      std::string path;
      for (std::size_t c = 1; c < step.chain.size(); ++c)
        path += (c > 1 ? "/" : "") + step.chain[c];
      js += "{\"path\":" + JsonString(path) + ",\"chain\":[";
      for (std::size_t c = 0; c < step.chain.size(); ++c)
        js += (c ? "," : "") + JsonString(step.chain[c]);
      js += "],\"active\":[";
      for (std::size_t a = 0; a < step.active.size(); ++a) {
        js += (a ? ",[" : "[") + std::to_string(step.active[a].first) + "," +
              std::to_string(step.active[a].second) + "]";
      }
      js += "],\"action\":" + JsonString(step.action) + ",\"call\":" + JsonString(step.call) +
            ",\"kind\":" + JsonString(step.kind) + ",\"outcome\":" + JsonString(step.outcome) +
            ",\"time\":" + Number(step.time, 3) + ",\"duration\":" + Number(step.duration, 3) +
            ",\"held\":" + JsonString(step.held) + ",\"note\":" + JsonString(step.note) +
            ",\"clearance\":" + (step.clearance ? Number(*step.clearance, 5) : "null");
      js += ",\"q\":";
      if (step.joints_known) {
        js += "[";
        for (std::size_t j = 0; j < step.joints_deg.size(); ++j) {
          js += (j ? "," : "") + Number(step.joints_deg[j], 2);
        }
        js += "],\"tcp\":[" + Number(step.tcp_position[0], 4) + "," +
              Number(step.tcp_position[1], 4) + "," + Number(step.tcp_position[2], 4) +
              "],\"rpy\":[" + Number(step.tcp_rpy_deg[0], 2) + "," +
              Number(step.tcp_rpy_deg[1], 2) + "," + Number(step.tcp_rpy_deg[2], 2) + "]";
      } else {
        js += "null,\"tcp\":null,\"rpy\":null";
      }
      js += ",\"bodies\":[";
      for (std::size_t b = 0; b < step.bodies.size(); ++b) {
        const Body& body = step.bodies[b];
        js += (b ? ",[" : "[") + JsonString(body.kind) + "," + JsonString(body.name) + "," +
              JsonString(ProjectedPath(body, true)) + "," + JsonString(ProjectedPath(body, false)) +
              "]";
      }
      js += "]}";
    }
    js += "]}";
  }
  return js + "];";
}

}  // namespace lr::html
