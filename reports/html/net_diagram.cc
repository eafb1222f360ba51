#include "reports/html/net_diagram.h"

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <memory>
#include <mutex>

namespace lr::html {
namespace {

constexpr std::size_t kBigNetEdges = 400;

// Graphviz treats `\` sequences in labels as escapes (`\N`, `\n`); names are shown as written.
std::string Label(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '\\') out += '\\';
    out += c;
  }
  return out;
}

void Set(void* object, const char* name, const std::string& value) {
  agsafeset(object, const_cast<char*>(name), const_cast<char*>(value.c_str()),
            const_cast<char*>(""));
}

// One Graphviz context for the process: creating one loads the plugin configuration, which
// costs more than laying out a small net.
// Graphviz's messages (layout warnings) would go to stderr; library code never writes there, and
// a layout problem shows in the drawing itself.
int DiscardMessage(char*) { return 0; }

GVC_t* Context() {
  static GVC_t* context = [] {
    agseterrf(DiscardMessage);
    return gvContext();
  }();
  return context;
}
std::mutex context_mutex;

}  // namespace

std::string NetSvg(const NetGraph& net, int net_index, std::string_view id_prefix) {
  const std::lock_guard lock(context_mutex);
  Agraph_t* graph = agopen(const_cast<char*>("net"), Agdirected, nullptr);
  Set(graph, "rankdir", "LR");
  Set(graph, "fontname", "Helvetica");
  Set(graph, "nodesep", "0.3");
  Set(graph, "ranksep", "0.45");
  Set(graph, "bgcolor", "transparent");
  // Big nets: dot's crossing minimisation, label placement (every edge label is a virtual node)
  // and spline routing take minutes beyond a few hundred edges. They are laid out by sfdp
  // (force-directed, multilevel) with straight edges and the labels in tooltips instead: a
  // 1,000-node net in seconds, still laid out before the page is written.
  const bool big = net.edges.size() > kBigNetEdges;
  if (big) {
    Set(graph, "overlap", "prism");
    Set(graph, "splines", "false");
    Set(graph, "outputorder", "edgesfirst");
  }
  const std::string prefix = std::string(id_prefix) + "-" + std::to_string(net_index) + "-";
  std::vector<Agnode_t*> nodes;
  for (std::size_t i = 0; i < net.nodes.size(); ++i) {
    const NetNode& node = net.nodes[i];
    Agnode_t* n = agnode(graph, const_cast<char*>(("n" + std::to_string(i)).c_str()), 1);
    Set(n, "fontname", "Helvetica");
    Set(n, "fontsize", "11");
    Set(n, "id", prefix + std::to_string(i));
    std::string classes = "node";
    switch (node.kind) {
      case NetNode::Kind::kStart:
        Set(n, "shape", "circle");
        Set(n, "label", "start");
        Set(n, "width", "0.3");
        classes += " kind-start";
        break;
      case NetNode::Kind::kOutcome:
        // An outcome ends the net: a double border, like a final state.
        Set(n, "shape", "box");
        Set(n, "style", "rounded");
        Set(n, "peripheries", "2");
        Set(n, "label", Label(node.name));
        classes += " kind-outcome";
        break;
      case NetNode::Kind::kNode:
        Set(n, "shape", "box");
        Set(n, "style", "rounded,filled");
        Set(n, "label", Label(node.name + "\n" + node.model));
        classes += " kind-" + node.model_kind;
        if (node.target_net >= 0) {
          Set(n, "href", "#net-" + std::to_string(node.target_net));
          Set(n, "tooltip", "open " + node.model_kind + " " + node.model);
        } else if (node.target_action >= 0) {
          Set(n, "href", "#action-" + std::to_string(node.target_action));
          Set(n, "tooltip", "show action " + node.model);
        } else {
          Set(n, "tooltip", node.model_kind + " " + node.model);
        }
        break;
    }
    if (!node.worst.empty()) classes += " sev-" + node.worst;
    if (node.unreachable) classes += " unreachable";
    Set(n, "class", classes);
    nodes.push_back(n);
  }
  for (std::size_t e = 0; e < net.edges.size(); ++e) {
    const NetEdge& edge = net.edges[e];
    Agedge_t* a = agedge(graph, nodes[edge.from], nodes[edge.to],
                         const_cast<char*>(("e" + std::to_string(e)).c_str()), 1);
    Set(a, "fontname", "Helvetica");
    Set(a, "fontsize", "9");
    Set(a, "id", prefix + "e" + std::to_string(e));
    if (!edge.label.empty()) Set(a, big ? "tooltip" : "label", Label(edge.label));
    std::string classes = edge.dead ? "edge dead" : "edge";
    if (!edge.worst.empty()) classes += " sev-" + edge.worst;
    Set(a, "class", classes);
  }
  GVC_t* context = Context();
  std::string svg;
  if (gvLayout(context, graph, big ? "sfdp" : "dot") == 0) {
    char* data = nullptr;
    unsigned int length = 0;
    if (gvRenderData(context, graph, "svg", &data, &length) == 0 && data != nullptr) {
      svg.assign(data, length);
    }
    gvFreeRenderData(data);
    gvFreeLayout(context, graph);
  }
  agclose(graph);
  // The prologue and doctype belong to a standalone file, not to an inline element.
  if (const auto at = svg.find("<svg"); at != std::string::npos) svg.erase(0, at);
  return svg;
}

}  // namespace lr::html
