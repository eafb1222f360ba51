// Gathering for `lightrocks report` (pipeline/report_gather.h): the nets to draw, their graphs, and
// the findings with their source excerpts, attached to the nodes and edges they are about.
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

#include "pipeline/report_gather.h"
#include "reports/location.h"

namespace lr::report {
namespace {

constexpr std::size_t kMaxExcerptLines = 4;
constexpr std::size_t kMaxExcerptContext = 120;  // bytes shown either side of a span on a line

bool IsNet(const ModelSymbol& model) {
  return model.kind == ast::ModelKind::kSkill || model.kind == ast::ModelKind::kTask ||
         model.kind == ast::ModelKind::kProcess;
}

// Moves `at` back to the start of a UTF-8 sequence, so that a cut line stays valid UTF-8.
std::size_t CodePointStart(std::string_view text, std::size_t at) {
  while (at > 0 && at < text.size() && (static_cast<unsigned char>(text[at]) & 0xC0) == 0x80) --at;
  return at;
}

std::vector<html::ExcerptLine> Excerpt(const SourceManager& sources, Span span) {
  std::vector<html::ExcerptLine> lines;
  if (!span.valid()) return lines;
  const SourceFile& file = sources.file(span.file);
  const std::string_view text = file.text();
  const std::size_t begin = std::min<std::size_t>(span.begin, text.size());
  const std::size_t end = std::clamp<std::size_t>(span.end, begin, text.size());
  std::size_t line_begin = text.rfind('\n', begin == 0 ? 0 : begin - 1);
  line_begin = (line_begin == std::string_view::npos || begin == 0) ? 0 : line_begin + 1;
  if (begin > 0 && text[begin - 1] == '\n') line_begin = begin;
  while (lines.size() < kMaxExcerptLines && line_begin <= text.size()) {
    std::size_t line_end = text.find('\n', line_begin);
    if (line_end == std::string_view::npos) line_end = text.size();
    const std::size_t mark_begin = std::clamp(begin, line_begin, line_end);
    const std::size_t mark_end = std::clamp(end, mark_begin, line_end);
    html::ExcerptLine line;
    line.number = file.Locate(static_cast<std::uint32_t>(line_begin)).line;
    std::size_t from = line_begin;
    if (mark_begin - from > kMaxExcerptContext)
      from = CodePointStart(text, mark_begin - kMaxExcerptContext);
    std::size_t to = line_end;
    if (to - mark_end > kMaxExcerptContext)
      to = CodePointStart(text, mark_end + kMaxExcerptContext);
    line.before =
        (from > line_begin ? "…" : "") + std::string(text.substr(from, mark_begin - from));
    line.marked = std::string(text.substr(mark_begin, mark_end - mark_begin));
    line.after = std::string(text.substr(mark_end, to - mark_end)) + (to < line_end ? "…" : "");
    if (!line.after.empty() && line.after.back() == '\r') line.after.pop_back();
    lines.push_back(std::move(line));
    if (line_end >= end || line_end >= text.size()) break;
    line_begin = line_end + 1;
  }
  return lines;
}

bool Inside(Span inner, Span outer) {
  return inner.valid() && outer.valid() && inner.file == outer.file && inner.begin >= outer.begin &&
         inner.end <= outer.end;
}

// Processes first, then tasks, then skills.
int KindRank(const ModelSymbol& model) {
  switch (model.kind) {
    case ast::ModelKind::kProcess:
      return 0;
    case ast::ModelKind::kTask:
      return 1;
    default:
      return 2;
  }
}

int Rank(const std::string& severity) {
  return severity == "error" ? 3 : severity == "warning" ? 2 : severity == "note" ? 1 : 0;
}

}  // namespace

// The nets the page draws: every requested skill, task and process, and every net they use
// (so that drill-down always finds a diagram), requested ones first, each by qualified name.
std::vector<const ModelSymbol*> NetsToDraw(const CheckRun& run) {
  std::set<const ModelSymbol*> wanted;
  std::vector<const ModelSymbol*> pending;
  for (const ModelSymbol& model : run.symbols->models()) {
    if (IsNet(model) && run.models.files[model.file_index].requested) {
      wanted.insert(&model);
      pending.push_back(&model);
    }
  }
  while (!pending.empty()) {
    const ModelSymbol* model = pending.back();
    pending.pop_back();
    for (const ModelSymbol* node : run.program->info(model).node_models) {
      if (node != nullptr && IsNet(*node) && wanted.insert(node).second) pending.push_back(node);
    }
  }
  std::set<const ModelSymbol*> used;  // by another drawn net
  for (const ModelSymbol* model : wanted) {
    for (const ModelSymbol* node : run.program->info(model).node_models) {
      if (node != nullptr && node != model) used.insert(node);
    }
  }
  std::vector<const ModelSymbol*> nets(wanted.begin(), wanted.end());
  auto key = [&](const ModelSymbol* m) {
    return std::make_tuple(!run.models.files[m->file_index].requested, used.contains(m),
                           KindRank(*m), std::string_view(m->qualified_name));
  };
  std::sort(nets.begin(), nets.end(),
            [&](const ModelSymbol* a, const ModelSymbol* b) { return key(a) < key(b); });
  return nets;
}

std::string DefaultTitle(const CheckRun& run, const std::vector<std::string>& paths,
                         const std::string& workcell) {
  namespace fs = std::filesystem;
  // The requested nets no requested net uses, of the highest layer among them (the processes
  // of a library; its tasks when it has no process).
  std::set<const ModelSymbol*> used;
  for (const ModelSymbol& model : run.symbols->models()) {
    if (!run.models.files[model.file_index].requested) continue;
    for (const ModelSymbol* node : run.program->info(&model).node_models) {
      if (node != nullptr && node != &model) used.insert(node);
    }
  }
  std::vector<const ModelSymbol*> top_nets;
  for (const ModelSymbol& model : run.symbols->models()) {
    if (IsNet(model) && run.models.files[model.file_index].requested && !used.contains(&model)) {
      top_nets.push_back(&model);
    }
  }
  int highest = 3;
  for (const ModelSymbol* net : top_nets) highest = std::min(highest, KindRank(*net));
  std::set<std::string> tops;
  for (const ModelSymbol* net : top_nets) {
    if (KindRank(*net) == highest) tops.insert(net->name);
  }
  const fs::path cell = workcell.empty() ? fs::path() : fs::absolute(workcell).lexically_normal();
  std::vector<std::string> given;
  for (const std::string& path : paths) {
    const fs::path absolute = fs::absolute(path).lexically_normal();
    if (!cell.empty() && absolute == cell) continue;
    // `.` and `models/` name the folder they are.
    std::string name = absolute.filename().string();
    if (name.empty()) name = absolute.parent_path().filename().string();
    if (name.empty()) name = absolute.string();
    if (std::find(given.begin(), given.end(), name) == given.end()) given.push_back(name);
  }
  auto join = [](const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
    return out;
  };
  constexpr std::size_t kMaxNamed = 3;
  std::string title = "LightRocks report";
  if (!tops.empty() && tops.size() <= kMaxNamed) {
    title += ": " + join(std::vector<std::string>(tops.begin(), tops.end()));
    if (!given.empty()) title += " (" + join(given) + ")";
  } else if (!given.empty()) {
    title += ": " + join(given);
  }
  return title;
}

std::vector<std::string> CompliantContacts(const WorkcellValue& workcell) {
  std::vector<std::string> contacts;
  for (const WorkcellContact& contact : workcell.contacts) {
    contacts.push_back(contact.first.name + " with " + contact.second.name);
  }
  return contacts;
}

// Nodes: 0 is `start`, then the net's nodes in source order, then its outcomes.
// `edge_spans` gets where each edge comes from, for AttachFinding.
html::NetGraph NetGraphOf(const CheckRun& run, const ModelSymbol& model,
                          const std::map<const ModelSymbol*, int>& index,
                          const std::map<const ModelSymbol*, int>& action_index,
                          std::vector<EdgeSpan>& edge_spans) {
  html::NetGraph graph;
  graph.name = model.name;
  graph.qualified_name = model.qualified_name;
  graph.kind = std::string(Spelling(model.kind));
  graph.file = run.models.files[model.file_index].display_path;
  graph.requested = run.models.files[model.file_index].requested;
  const auto* net = std::get_if<ast::Net>(&model.file->model);
  if (net == nullptr) return graph;
  graph.nodes.push_back({html::NetNode::Kind::kStart, "start", "", "", -1, -1, "", false, {}});
  const auto& node_models = run.program->info(&model).node_models;
  std::map<std::string, int> by_name;
  for (std::size_t i = 0; i < net->nodes.size(); ++i) {
    html::NetNode node;
    node.name = net->nodes[i].name.name;
    node.model = net->nodes[i].model.parts.empty() ? "" : net->nodes[i].model.parts.back().name;
    const ModelSymbol* target = i < node_models.size() ? node_models[i] : nullptr;
    node.model_kind = target != nullptr ? std::string(Spelling(target->kind)) : "unresolved";
    if (target != nullptr) {
      if (auto it = index.find(target); it != index.end()) node.target_net = it->second;
      if (auto it = action_index.find(target); it != action_index.end()) {
        node.target_action = it->second;
      }
    }
    by_name.emplace(node.name, static_cast<int>(graph.nodes.size()));
    graph.nodes.push_back(std::move(node));
  }
  for (const ast::Identifier& outcome : net->outcomes) {
    by_name.emplace(outcome.name, static_cast<int>(graph.nodes.size()));
    graph.nodes.push_back(
        {html::NetNode::Kind::kOutcome, outcome.name, "", "", -1, -1, "", false, {}});
  }
  for (const ast::Transition& t : net->transitions) {
    auto target = by_name.find(t.target.name);
    if (target == by_name.end()) continue;
    if (t.from_start) {
      graph.edges.push_back({0, target->second, "", false, ""});
      edge_spans.push_back({Span{}, t.span});
    }
    for (const ast::TransitionSource& source : t.sources) {
      auto from = by_name.find(source.node.name);
      if (from == by_name.end()) continue;
      graph.edges.push_back({from->second, target->second,
                             source.outcome ? source.outcome->name : std::string(), false, ""});
      edge_spans.push_back({source.span, t.span});
    }
  }
  return graph;
}

// Marks the nodes and edges a finding is about: its primary span inside a node declaration, a
// transition source or a transition's assignments, or, for findings of the simulation, the last
// step of its witness.
void AttachFinding(const std::vector<const ModelSymbol*>& nets,
                   const std::vector<std::vector<EdgeSpan>>& edge_spans,
                   std::vector<html::NetGraph>& graphs, const Diagnostic& d, int finding,
                   html::Finding& out) {
  const std::string severity(SeverityName(d.severity));
  auto mark = [&](int k, int node) {
    html::NetNode& n = graphs[k].nodes[node];
    if (Rank(severity) > Rank(n.worst)) n.worst = severity;
    if (d.code == Code::LR403) n.unreachable = true;
    if (n.findings.empty() || n.findings.back() != finding) n.findings.push_back(finding);
    if (out.net < 0) {
      out.net = k;
      out.node = node;
    }
  };
  std::vector<Span> spans{d.span};
  if (!d.witness.empty()) spans.push_back(d.witness.back().span);
  for (const Span span : spans) {
    if (!span.valid()) continue;
    for (std::size_t k = 0; k < nets.size(); ++k) {
      const auto* net = std::get_if<ast::Net>(&nets[k]->file->model);
      if (net == nullptr || span.file != net->span.file) continue;
      for (std::size_t i = 0; i < net->nodes.size(); ++i) {
        if (Inside(span, net->nodes[i].span)) mark(static_cast<int>(k), static_cast<int>(i) + 1);
      }
      for (std::size_t e = 0; e < edge_spans[k].size(); ++e) {
        html::NetEdge& edge = graphs[k].edges[e];
        if (Inside(span, edge_spans[k][e].source)) {
          // A finding at a transition's `node:outcome` (LR402, LR405, LR409) is about its
          // source node.
          if (d.code == Code::LR402) edge.dead = true;
          mark(static_cast<int>(k), edge.from);
        } else if (Inside(span, edge_spans[k][e].transition)) {
          // Elsewhere in a transition, in its assignments (LR109, LR301, LR303, LR304, and the
          // findings at a taught pose a process hands down): about the edge and the node whose
          // parameters it assigns. A transition with several sources is one edge each.
          bool in_source = false;
          for (const EdgeSpan& other : edge_spans[k]) {
            in_source |= other.transition == edge_spans[k][e].transition &&
                         Inside(span, other.source);
          }
          if (in_source) continue;
          if (Rank(severity) > Rank(edge.worst)) edge.worst = severity;
          mark(static_cast<int>(k), edge.to);
        }
      }
    }
  }
}

html::Finding FindingOf(const Diagnostic& d, const SourceManager& sources) {
  html::Finding f;
  f.code = std::string(Info(d.code).name);
  f.severity = std::string(SeverityName(d.severity));
  f.message = d.message;
  f.location = FormatLocation(sources, d.span);
  f.excerpt = Excerpt(sources, d.span);
  for (const DiagnosticNote& note : d.notes) {
    f.notes.push_back({note.message, note.span.valid() ? FormatLocation(sources, note.span) : ""});
  }
  if (d.help) f.help = *d.help;
  for (const WitnessStep& step : d.witness) f.witness.push_back(step.label);
  return f;
}

}  // namespace lr::report
