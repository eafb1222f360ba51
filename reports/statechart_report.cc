#include "reports/statechart_report.h"

#include <nlohmann/json.hpp>

#include "reports/location.h"

namespace lr {
namespace {

using Json = nlohmann::ordered_json;

std::string_view KindName(StatechartState::Kind kind) {
  switch (kind) {
    case StatechartState::Kind::kComposite: return "composite";
    case StatechartState::Kind::kSimple: return "simple";
    case StatechartState::Kind::kFinal: return "final";
  }
  return "simple";
}

std::string_view SourceName(StatechartBinding::Source source) {
  switch (source) {
    case StatechartBinding::Source::kAssigned: return "assigned";
    case StatechartBinding::Source::kPropagated: return "propagated";
    case StatechartBinding::Source::kDefault: return "default";
    case StatechartBinding::Source::kRuntime: return "runtime";
  }
  return "runtime";
}

std::string DotEscape(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out;
}

Json BindingsJson(const std::vector<StatechartBinding>& bindings) {
  Json out = Json::array();
  for (const StatechartBinding& b : bindings) {
    out.push_back(Json{{"parameter", b.parameter}, {"source", SourceName(b.source)},
                       {"value", b.text}});
  }
  return out;
}

}  // namespace

std::string StatechartJson(const Statechart& chart, const SourceManager& sources) {
  Json states = Json::array();
  for (std::size_t i = 0; i < chart.states.size(); ++i) {
    const StatechartState& s = chart.states[i];
    Json state{{"id", i}, {"kind", KindName(s.kind)}, {"name", s.name}};
    state["model"] = s.model ? Json(s.model->qualified_name) : Json(nullptr);
    state["parent"] = s.parent >= 0 ? Json(s.parent) : Json(nullptr);
    state["children"] = s.children;
    state["initial"] = s.initial >= 0 ? Json(s.initial) : Json(nullptr);
    if (s.kind == StatechartState::Kind::kComposite) {
      state["initial_bindings"] = BindingsJson(s.initial_bindings);
    }
    state["location"] = FormatLocation(sources, s.span);
    states.push_back(std::move(state));
  }
  Json transitions = Json::array();
  for (const StatechartTransition& t : chart.transitions) {
    transitions.push_back(Json{{"source", t.source}, {"outcome", t.outcome}, {"target", t.target},
                               {"bindings", BindingsJson(t.bindings)},
                               {"location", FormatLocation(sources, t.span)}});
  }
  return Json{{"states", std::move(states)}, {"transitions", std::move(transitions)}}.dump(2) + "\n";
}

std::string StatechartDot(const Statechart& chart) {
  std::string out = "digraph statechart {\n  compound=true;\n  node [fontname=\"Helvetica\"];\n";
  // Composite states are clusters with an invisible anchor node for edges.
  std::vector<std::string> ids(chart.states.size());
  for (std::size_t i = 0; i < chart.states.size(); ++i) ids[i] = "s" + std::to_string(i);
  auto emit = [&](auto&& self, int state, int depth) -> void {
    const StatechartState& s = chart.states[state];
    const std::string indent(static_cast<std::size_t>(depth) * 2, ' ');
    if (s.kind == StatechartState::Kind::kComposite) {
      out += indent + "subgraph cluster_" + ids[state] + " {\n";
      out += indent + "  label=\"" + DotEscape(s.name + " : " + s.model->name) + "\";\n";
      out += indent + "  " + ids[state] + " [shape=point, style=invis];\n";
      if (s.initial >= 0) {
        out += indent + "  " + ids[state] + "_init [shape=circle, width=0.15, style=filled, "
               "fillcolor=black, label=\"\"];\n";
      }
      for (int child : s.children) self(self, child, depth + 1);
      out += indent + "}\n";
    } else if (s.kind == StatechartState::Kind::kSimple) {
      out += indent + ids[state] + " [shape=box, style=rounded, label=\"" +
             DotEscape(s.name + " : " + s.model->name) + "\"];\n";
    } else {
      out += indent + ids[state] + " [shape=doublecircle, label=\"" + DotEscape(s.name) + "\"];\n";
    }
  };
  emit(emit, 0, 1);
  auto anchor = [&](int state) { return ids[state]; };
  for (std::size_t i = 0; i < chart.states.size(); ++i) {
    const StatechartState& s = chart.states[i];
    if (s.kind == StatechartState::Kind::kComposite && s.initial >= 0) {
      out += "  " + ids[i] + "_init -> " + anchor(s.initial) + ";\n";
    }
  }
  for (const StatechartTransition& t : chart.transitions) {
    std::string label = DotEscape(t.outcome);
    for (const StatechartBinding& b : t.bindings) {
      if (b.source == StatechartBinding::Source::kAssigned) {
        label += "\\n" + DotEscape(b.parameter + " = " + b.text);
      }
    }
    out += "  " + anchor(t.source) + " -> " + anchor(t.target) + " [label=\"" + label + "\"";
    if (chart.states[t.source].kind == StatechartState::Kind::kComposite) {
      out += ", ltail=cluster_" + ids[t.source];
    }
    if (chart.states[t.target].kind == StatechartState::Kind::kComposite) {
      out += ", lhead=cluster_" + ids[t.target];
    }
    out += "];\n";
  }
  out += "}\n";
  return out;
}

}  // namespace lr
