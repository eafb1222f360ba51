// The net analyses. One net is a graph: nodes, and for each node one edge per outcome its model
// can finish with. Everything here is iterative (no recursion), so a net of 100,000 nodes and
// 1,000,000 transitions needs no deep stack.
#include "analysis/net_analysis.h"

#include <algorithm>
#include <set>
#include <unordered_map>

#include "analysis/internal/fix_edits.h"
#include "analysis/internal/name_index.h"

namespace lr {
namespace {

constexpr int kNone = -1;

struct Edge {
  int transition = kNone;  // index into ast::Net::transitions
  Span source_span;
};

// Where a transition leads.
struct Target {
  int node = kNone;
  int outcome = kNone;
};

class NetAnalyzer {
 public:
  NetAnalyzer(const Program& program, const ModelSymbol& model, NetAnalysis& analysis,
              DiagnosticSink& sink, bool structure_broken)
      : structure_broken_(structure_broken),
        program_(program),
        model_(model),
        net_(std::get<ast::Net>(model.file->model)),
        info_(program.info(&model)),
        analysis_(analysis),
        sink_(sink) {}

  OutcomeSummary Run();

 private:
  bool structure_broken_;
  // The node's model's declared outcomes; only for a resolved node.
  const std::vector<std::string>& Declared(int node) const { return *declared_[node]; }
  const OutcomeSummary& Possible(int node) const {
    return analysis_.summaries[SummaryIndex(info_.node_models[node])];
  }
  std::size_t SummaryIndex(const ModelSymbol* symbol) const {
    return static_cast<std::size_t>(symbol - program_.symbols().models().data());
  }
  // Indices into Declared(node) of the outcomes the node's model can finish with, computed once
  // per model (the hot loops compare ints, not strings); only for a resolved node.
  const std::vector<int>& PossibleIndices(int node) const { return *possible_[node]; }
  void IndexNodeModels();
  static int IndexOf(const std::vector<std::string>& names, std::string_view name) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return static_cast<int>(i);
    }
    return kNone;
  }
  std::string NodeName(int node) const { return net_.nodes[node].name.name; }
  std::string_view Text() const { return program_.models().sources.file(model_.file->file).text(); }
  std::string Where() const {
    return std::string(Spelling(model_.kind)) + " `" + model_.name + "`";
  }
  bool BuildEdges();
  void Explore();
  std::vector<WitnessStep> PathTo(int node) const;
  void CoReachability();
  void ReportFindings();
  void ReportCycles();

  const Program& program_;
  const ModelSymbol& model_;
  const ast::Net& net_;
  const ModelInfo& info_;
  NetAnalysis& analysis_;
  DiagnosticSink& sink_;

  bool complete_ = true;  // every node resolved
  // Edges in one array (compressed rows): node u's edge for its model's k-th declared outcome is
  // edges_[edge_begin_[u] + k]. One allocation, not one per node, for nets of 100,000 nodes.
  std::vector<Edge> edges_;
  std::vector<int> edge_begin_;
  Edge& EdgeAt(int u, int k) { return edges_[static_cast<std::size_t>(edge_begin_[u] + k)]; }
  int EdgeCount(int u) const { return edge_begin_[u + 1] - edge_begin_[u]; }
  std::vector<Target> targets_;           // per transition
  std::vector<int> starts_;
  int start_node_ = kNone;
  // Exploration.
  std::vector<int> distance_;
  std::vector<int> parent_;            // node before, kNone for the start node
  std::vector<int> via_;               // outcome of the parent that led here (declared index)
  std::vector<Span> via_span_;
  std::vector<int> order_;             // nodes in BFS order
  std::vector<bool> outcome_reached_;
  std::vector<bool> co_reachable_;
  // Per node, for the hot loops: no lookup by model. Null for an unresolved node.
  std::vector<const std::vector<std::string>*> declared_;
  std::vector<const std::vector<int>*> possible_;
  // PossibleIndices of each distinct node model; possible_ points into it.
  std::vector<std::vector<int>> possible_by_model_;
};

void NetAnalyzer::IndexNodeModels() {
  const std::size_t n = net_.nodes.size();
  declared_.assign(n, nullptr);
  possible_.assign(n, nullptr);
  std::vector<int> slot_of_node(n, kNone);
  // A net uses few distinct models (40 in a net of 100,000 nodes from lr_gen_library).
  std::unordered_map<const ModelSymbol*, int> slot_of_model;
  for (std::size_t i = 0; i < n; ++i) {
    const ModelSymbol* model = info_.node_models[i];
    if (model == nullptr) continue;
    const auto [slot, inserted] =
        slot_of_model.try_emplace(model, static_cast<int>(possible_by_model_.size()));
    if (inserted) {
      std::vector<int>& indices = possible_by_model_.emplace_back();
      const std::vector<std::string>& declared = program_.info(model).outcomes;
      for (const std::string& outcome : Possible(static_cast<int>(i)).outcomes) {
        const int index = IndexOf(declared, outcome);
        if (index != kNone) indices.push_back(index);
      }
    }
    declared_[i] = &program_.info(model).outcomes;
    slot_of_node[i] = slot->second;
  }
  // possible_by_model_ no longer grows: its elements keep their addresses.
  for (std::size_t i = 0; i < n; ++i) {
    if (slot_of_node[i] != kNone) possible_[i] = &possible_by_model_[slot_of_node[i]];
  }
}

bool NetAnalyzer::BuildEdges() {
  const int node_count = static_cast<int>(net_.nodes.size());
  IndexNodeModels();
  // The nodes the transitions name, as resolution found them (ModelInfo::target_nodes and
  // source_nodes). A program whose resolution did not record them has its names looked up here;
  // both ways give the same nodes (tests/analysis/net_property_test.cc).
  const bool recorded = info_.target_nodes.size() == net_.transitions.size();
  internal::NameIndex node_index(recorded ? 0 : net_.nodes.size(), [this](int i) {
    return std::string_view(net_.nodes[static_cast<std::size_t>(i)].name.name);
  });
  if (!recorded) {
    for (int i = 0; i < node_count; ++i) node_index.TryEmplace(i);
  }
  std::size_t next_source = 0;  // into info_.source_nodes
  auto source_node = [&](const ast::TransitionSource& source) {
    if (!recorded) return node_index.Find(source.node.name);
    const std::size_t k = next_source++;
    return k < info_.source_nodes.size() ? info_.source_nodes[k] : kNone;
  };
  edge_begin_.assign(net_.nodes.size() + 1, 0);
  for (int i = 0; i < node_count; ++i) {
    const int count = info_.node_models[i] == nullptr ? 0 : static_cast<int>(Declared(i).size());
    if (info_.node_models[i] == nullptr) complete_ = false;
    edge_begin_[i + 1] = edge_begin_[i] + count;
  }
  edges_.assign(static_cast<std::size_t>(edge_begin_[node_count]), Edge{});
  targets_.assign(net_.transitions.size(), Target{});
  struct Omitted {
    int node;
    int transition;
    Span span;
  };
  std::vector<Omitted> omitted;
  for (std::size_t t = 0; t < net_.transitions.size(); ++t) {
    const ast::Transition& transition = net_.transitions[t];
    if (const int node = recorded ? info_.target_nodes[t] : node_index.Find(transition.target.name);
        node != kNone) {
      targets_[t].node = node;
    } else {
      targets_[t].outcome = IndexOf(info_.outcomes, transition.target.name);
    }
    if (transition.from_start) {
      starts_.push_back(static_cast<int>(t));
      next_source += transition.sources.size();
      continue;
    }
    for (const ast::TransitionSource& source : transition.sources) {
      const int node = source_node(source);
      if (node == kNone || info_.node_models[node] == nullptr) continue;
      const auto& declared = Declared(node);
      int outcome = kNone;
      if (source.outcome) {
        outcome = IndexOf(declared, source.outcome->name);
      } else if (declared.size() == 1) {
        outcome = 0;
      } else {
        // LR408 (reported by resolution): the user meant some outcome. Let the transition stand
        // for every outcome not otherwise handled, so the omission causes no LR404 or LR401.
        omitted.push_back({node, static_cast<int>(t), source.span});
        continue;
      }
      if (outcome == kNone) continue;  // LR104, reported by resolution
      Edge& edge = EdgeAt(node, outcome);
      if (edge.transition != kNone) {
        Diagnostic& d = sink_.Report(
            Code::LR405, source.span,
            "second transition for `" + source.node.name + ":" + declared[outcome] + "` in " +
                Where() + "; execution could take either");
        d.notes.push_back({"the first is here", edge.source_span});
        d.help = "keep one transition per node and outcome";
        continue;
      }
      edge = Edge{static_cast<int>(t), source.span};
    }
  }
  for (const Omitted& o : omitted) {
    for (int k = 0; k < EdgeCount(o.node); ++k) {
      Edge& edge = EdgeAt(o.node, k);
      if (edge.transition == kNone) edge = Edge{o.transition, o.span};
    }
  }
  if (starts_.empty()) {
    Diagnostic& d = sink_.Report(Code::LR406, net_.name.span,
                                 Where() + " has no `start` transition");
    if (!net_.nodes.empty()) {
      // The first node, when a transition without assignments can start it (LR303 otherwise).
      const std::string& first = net_.nodes[0].name.name;
      std::vector<std::string> needed;
      if (const ModelSymbol* node_model = info_.node_models[0]) {
        for (const ParamInfo& param : program_.info(node_model).params) {
          if (param.type.is_robot_api() || param.type.is_error() || param.decl->default_value ||
              info_.FindParam(param.decl->name.name) != nullptr) {
            continue;
          }
          needed.push_back("`" + param.decl->name.name + "`");
        }
      }
      if (needed.empty()) {
        const std::string line = "start -> " + first + ";";
        d.help = "add `" + line + "`";
        d.fix = net_.transitions.empty()
                    ? internal::InsertLineAfter(
                          net_.name.span.file, Text(), net_.nodes.back().span.end,
                          net_.nodes.back().span.begin, line, "add `" + line + "`")
                    : internal::InsertLineBefore(net_.name.span.file, Text(),
                                                 net_.transitions.front().span.begin, line,
                                                 "add `" + line + "`");
      } else {
        std::string list;
        for (std::size_t i = 0; i < needed.size(); ++i) {
          list += (i == 0 ? "" : i + 1 == needed.size() ? " and " : ", ") + needed[i];
        }
        d.help = "add a `start` transition to `" + first + "` that assigns " + list;
      }
    }
    return false;
  }
  for (std::size_t k = 1; k < starts_.size(); ++k) {
    Diagnostic& d = sink_.Report(Code::LR406, net_.transitions[starts_[k]].span,
                                 Where() + " has " + std::to_string(starts_.size()) +
                                     " `start` transitions; a net starts at exactly one node");
    d.notes.push_back({"the first is here", net_.transitions[starts_[0]].span});
  }
  start_node_ = targets_[starts_[0]].node;
  return start_node_ != kNone;
}

void NetAnalyzer::Explore() {
  const std::size_t n = net_.nodes.size();
  distance_.assign(n, kNone);
  parent_.assign(n, kNone);
  via_.assign(n, kNone);
  via_span_.assign(n, {});
  outcome_reached_.assign(info_.outcomes.size(), false);
  distance_[start_node_] = 0;
  order_.push_back(start_node_);
  for (std::size_t head = 0; head < order_.size(); ++head) {
    const int u = order_[head];
    for (int index : PossibleIndices(u)) {
      const Edge& edge = EdgeAt(u, index);
      if (edge.transition == kNone) continue;
      const Target& target = targets_[edge.transition];
      if (target.outcome != kNone) outcome_reached_[target.outcome] = true;
      if (target.node != kNone && distance_[target.node] == kNone) {
        distance_[target.node] = distance_[u] + 1;
        parent_[target.node] = u;
        via_[target.node] = index;
        via_span_[target.node] = edge.source_span;
        order_.push_back(target.node);
      }
    }
  }
}

std::vector<WitnessStep> NetAnalyzer::PathTo(int node) const {
  std::vector<WitnessStep> steps;
  for (int v = node; parent_[v] != kNone; v = parent_[v]) {
    steps.push_back({NodeName(parent_[v]) + ":" + Declared(parent_[v])[via_[v]], via_span_[v]});
  }
  std::reverse(steps.begin(), steps.end());
  return steps;
}

void NetAnalyzer::CoReachability() {
  // Backwards from the nodes that end the net's execution: a live edge to an outcome, or an
  // unhandled outcome (stuck: LR404 reports it, so it does not also count as a livelock).
  const std::size_t n = net_.nodes.size();
  // Predecessor lists in compressed rows: counted first, then filled.
  std::vector<int> pred_begin(n + 1, 0);
  for (int u : order_) {
    for (int index : PossibleIndices(u)) {
      const Edge& edge = EdgeAt(u, index);
      if (edge.transition == kNone) continue;
      const int v = targets_[edge.transition].node;
      if (v != kNone) ++pred_begin[static_cast<std::size_t>(v) + 1];
    }
  }
  for (std::size_t v = 0; v < n; ++v) pred_begin[v + 1] += pred_begin[v];
  std::vector<int> predecessors(static_cast<std::size_t>(pred_begin[n]));
  std::vector<int> fill(pred_begin.begin(), pred_begin.end() - 1);
  co_reachable_.assign(n, false);
  std::vector<int> stack;
  for (int u : order_) {
    bool ends = false;
    for (int index : PossibleIndices(u)) {
      const Edge& edge = EdgeAt(u, index);
      if (edge.transition == kNone) {
        ends = true;
        continue;
      }
      const Target& target = targets_[edge.transition];
      if (target.outcome != kNone) ends = true;
      if (target.node != kNone) predecessors[static_cast<std::size_t>(fill[target.node]++)] = u;
    }
    if (ends) {
      co_reachable_[u] = true;
      stack.push_back(u);
    }
  }
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (int p = pred_begin[v]; p < pred_begin[v + 1]; ++p) {
      const int u = predecessors[static_cast<std::size_t>(p)];
      if (!co_reachable_[u]) {
        co_reachable_[u] = true;
        stack.push_back(u);
      }
    }
  }
}

void NetAnalyzer::ReportFindings() {
  const std::size_t n = net_.nodes.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (distance_[i] != kNone || info_.node_models[i] == nullptr) continue;
    Diagnostic& d = sink_.Report(Code::LR403, net_.nodes[i].span,
                                 "node `" + net_.nodes[i].name.name + "` of " + Where() +
                                     " can never be reached from `start`");
    d.help = "connect it with a transition from a reachable node, or remove it";
  }
  for (int u : order_) {
    const auto& declared = Declared(u);
    const OutcomeSummary& possible = Possible(u);
    const ModelSymbol* node_model = info_.node_models[u];
    const auto& possible_indices = PossibleIndices(u);
    for (std::size_t k = 0; k < declared.size(); ++k) {
      const bool can = std::find(possible_indices.begin(), possible_indices.end(),
                                 static_cast<int>(k)) != possible_indices.end();
      const Edge& edge = EdgeAt(u, static_cast<int>(k));
      if (!can && edge.transition != kNone) {
        Diagnostic& d = sink_.Report(
            Code::LR402, edge.source_span,
            "dead transition: `" + NodeName(u) + "` (" + std::string(Spelling(node_model->kind)) +
                " `" + node_model->name + "`) can never finish with `" + declared[k] + "`");
        std::string list;
        for (const std::string& o : possible.outcomes) list += (list.empty() ? "`" : ", `") + o + "`";
        d.notes.push_back({"`" + node_model->name + "` can finish with " +
                               (list.empty() ? std::string("no outcome") : list),
                           node_model->file->model_name()->span});
      }
      if (can && edge.transition == kNone) {
        Diagnostic& d = sink_.Report(
            Code::LR404, net_.nodes[u].span,
            "outcome `" + declared[k] + "` of `" + NodeName(u) + "` is not handled");
        std::string list;
        for (std::size_t j = 0; j < possible.outcomes.size(); ++j) {
          if (j > 0) list += j + 1 == possible.outcomes.size() ? " or " : ", ";
          list += "`" + possible.outcomes[j] + "`";
        }
        d.notes.push_back({"`" + node_model->name + "` can finish with " + list,
                           node_model->file->model_name()->span});
        const std::string source = NodeName(u) + ":" + declared[k];
        if (const std::optional<std::string> target =
                internal::HandlingOutcome(declared[k], k == 0, info_.outcomes)) {
          const std::string line = source + " -> " + *target + ";";
          d.help = "add a transition such as `" + line + "`";
          const ast::Transition& last = net_.transitions.back();
          d.fix = internal::InsertLineAfter(last.span.file, Text(), last.span.end, last.span.begin,
                                            line, "add the transition `" + line + "`");
        } else {
          d.help = "add a transition for `" + source +
                   "`: to a node that recovers, or to a new outcome of " + Where();
        }
        d.witness = PathTo(u);
        d.witness.push_back({NodeName(u) + ":" + declared[k], net_.nodes[u].span});
      }
    }
  }
  for (std::size_t k = 0; k < info_.outcomes.size(); ++k) {
    if (outcome_reached_[k]) continue;
    Span span = net_.outcomes_span;
    for (const ast::Identifier& outcome : net_.outcomes) {
      if (outcome.name == info_.outcomes[k]) span = outcome.span;
    }
    Diagnostic& d = sink_.Report(Code::LR401, span,
                                 "outcome `" + info_.outcomes[k] + "` of " + Where() +
                                     " can never be reached");
    d.help = "add a transition to `" + info_.outcomes[k] +
             "` from a reachable node, or remove the outcome";
  }
  // LR407 at the entry of each region from which no outcome is reachable.
  auto report_livelock = [&](int v, std::vector<WitnessStep> path) {
    Diagnostic& d = sink_.Report(Code::LR407, net_.nodes[v].span,
                                 "livelock: from `" + NodeName(v) + "` no outcome of " + Where() +
                                     " can be reached");
    // The cycle it is caught in: follow the first possible outcome until a node repeats.
    std::vector<bool> seen(net_.nodes.size(), false);
    int u = v;
    while (u != kNone && !seen[u]) {
      seen[u] = true;
      int next = kNone;
      for (int index : PossibleIndices(u)) {
        if (EdgeAt(u, index).transition == kNone) continue;
        path.push_back({NodeName(u) + ":" + Declared(u)[index], EdgeAt(u, index).source_span});
        next = targets_[EdgeAt(u, index).transition].node;
        break;
      }
      u = next;
    }
    d.witness = std::move(path);
    d.help = "give the cycle a transition to one of the net's outcomes";
  };
  if (!co_reachable_[start_node_]) {
    report_livelock(start_node_, {});
  }
  std::vector<bool> reported(net_.nodes.size(), false);
  for (int u : order_) {
    if (!co_reachable_[u]) continue;
    for (int k = 0; k < EdgeCount(u); ++k) {
      const Edge& edge = EdgeAt(u, static_cast<int>(k));
      if (edge.transition == kNone) continue;
      const int v = targets_[edge.transition].node;
      if (v == kNone || co_reachable_[v] || reported[v] || v == start_node_) continue;
      const auto& possible = PossibleIndices(u);
      if (std::find(possible.begin(), possible.end(), static_cast<int>(k)) == possible.end()) {
        continue;
      }
      reported[v] = true;
      report_livelock(v, PathTo(v));
    }
  }
}

void NetAnalyzer::ReportCycles() {
  // Strongly connected components of the live graph over co-reachable nodes (iterative Tarjan).
  const int n = static_cast<int>(net_.nodes.size());
  // Successors in compressed rows, in the order of the possible outcomes.
  std::vector<int> successor_begin(static_cast<std::size_t>(n) + 1, 0);
  std::vector<int> successors;
  {
    std::vector<int> count(static_cast<std::size_t>(n), 0);
    for (int u : order_) {
      if (!co_reachable_[u]) continue;
      for (int index : PossibleIndices(u)) {
        if (EdgeAt(u, index).transition == kNone) continue;
        const int v = targets_[EdgeAt(u, index).transition].node;
        if (v != kNone && co_reachable_[v]) ++count[u];
      }
    }
    for (int u = 0; u < n; ++u) successor_begin[u + 1] = successor_begin[u] + count[u];
    successors.resize(static_cast<std::size_t>(successor_begin[n]));
    for (int u : order_) {
      if (!co_reachable_[u]) continue;
      int fill = successor_begin[u];
      for (int index : PossibleIndices(u)) {
        if (EdgeAt(u, index).transition == kNone) continue;
        const int v = targets_[EdgeAt(u, index).transition].node;
        if (v != kNone && co_reachable_[v]) successors[static_cast<std::size_t>(fill++)] = v;
      }
    }
  }
  std::vector<int> index(n, kNone), low(n, 0), component(n, kNone);
  std::vector<bool> on_stack(n, false);
  std::vector<int> stack;
  std::vector<std::pair<int, std::size_t>> call;  // node, next successor
  int counter = 0;
  int components = 0;
  for (int root : order_) {
    if (!co_reachable_[root] || index[root] != kNone) continue;
    call.push_back({root, 0});
    index[root] = low[root] = counter++;
    stack.push_back(root);
    on_stack[root] = true;
    while (!call.empty()) {
      auto& [u, next] = call.back();
      if (next < static_cast<std::size_t>(successor_begin[u + 1] - successor_begin[u])) {
        const int v = successors[static_cast<std::size_t>(successor_begin[u]) + next++];
        if (index[v] == kNone) {
          index[v] = low[v] = counter++;
          stack.push_back(v);
          on_stack[v] = true;
          call.push_back({v, 0});
        } else if (on_stack[v]) {
          low[u] = std::min(low[u], index[v]);
        }
        continue;
      }
      if (low[u] == index[u]) {
        int w;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = false;
          component[w] = components;
        } while (w != u);
        ++components;
      }
      const int finished = u;
      call.pop_back();
      if (!call.empty()) low[call.back().first] = std::min(low[call.back().first], low[finished]);
    }
  }
  // One note per cycle, at the transition that closes it: the edge back to the component's
  // node nearest to `start`.
  std::vector<int> entry(components, kNone);
  std::vector<int> size(components, 0);
  for (int u : order_) {
    if (component[u] == kNone) continue;
    ++size[component[u]];
    if (entry[component[u]] == kNone) entry[component[u]] = u;  // BFS order: nearest first
  }
  std::vector<bool> done(components, false);
  for (int u : order_) {
    const int c = component[u];
    if (c == kNone || done[c]) continue;
    for (int k : PossibleIndices(u)) {
      const std::string& outcome = Declared(u)[k];
      if (EdgeAt(u, static_cast<int>(k)).transition == kNone) continue;
      const int v = targets_[EdgeAt(u, static_cast<int>(k)).transition].node;
      if (v != entry[c] || component[v] != c || (size[c] == 1 && u != v)) continue;
      done[c] = true;
      // The cycle: from the entry along the BFS tree to u, then back.
      std::vector<int> chain;
      for (int w = u; w != entry[c] && w != kNone; w = parent_[w]) chain.push_back(w);
      std::string members = "`" + NodeName(entry[c]) + "`";
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) members += ", `" + NodeName(*it) + "`";
      Diagnostic& d = sink_.Report(Code::LR409, EdgeAt(u, static_cast<int>(k)).source_span,
                                   "the cycle through " + members + " in " + Where() +
                                       " can repeat without bound");
      d.witness = PathTo(u);
      d.witness.push_back({NodeName(u) + ":" + outcome, EdgeAt(u, static_cast<int>(k)).source_span});
      d.help = "if the retries must end, unroll the loop a fixed number of times or give it a "
               "transition that gives up";
      break;
    }
  }
}

OutcomeSummary NetAnalyzer::Run() {
  const bool started = BuildEdges();
  bool children_known = true;
  for (std::size_t i = 0; i < net_.nodes.size(); ++i) {
    if (info_.node_models[i] != nullptr && !Possible(static_cast<int>(i)).known) {
      children_known = false;
    }
  }
  if (!started || !complete_) return OutcomeSummary{info_.outcomes, false};
  // A net whose structure is broken (a syntax error, a misspelt node, outcome or target) is not
  // analysed: its reachability findings would be consequences of that error. Its declared
  // outcomes stand in for its parents.
  if (structure_broken_) return OutcomeSummary{info_.outcomes, false};
  Explore();
  CoReachability();
  ReportFindings();
  ReportCycles();
  OutcomeSummary summary;
  summary.known = children_known;
  for (std::size_t k = 0; k < info_.outcomes.size(); ++k) {
    if (outcome_reached_[k]) summary.outcomes.push_back(info_.outcomes[k]);
  }
  return summary;
}

}  // namespace

namespace {

// Errors that change what a net's graph is: syntax errors, unresolved or duplicate names, and
// transitions whose source, outcome or target is unknown or ambiguous. Type, unit and layer
// errors leave the graph as written, so the net is still analysed.
bool BreaksStructure(Code code) {
  switch (code) {
    case Code::LR001:
    case Code::LR002:
    case Code::LR003:
    case Code::LR004:
    case Code::LR101:
    case Code::LR102:
    case Code::LR103:
    case Code::LR104:
    case Code::LR408: return true;
    default: return false;
  }
}

// Analyses the nets `redo` marks (all when null), keeping the others' summaries of `previous`.
auto AnalyzeSome(const Program& program, DiagnosticSink& sink, const NetAnalysis* previous,
                 const std::vector<bool>* redo) -> NetAnalysis {
  std::set<FileId> broken;
  for (const Diagnostic& d : sink.diagnostics()) {
    if (d.severity == Severity::kError && d.span.valid() && BreaksStructure(d.code)) {
      broken.insert(d.span.file);
    }
  }
  NetAnalysis analysis;
  analysis.summaries.resize(program.infos().size());
  const auto& models = program.symbols().models();
  for (std::size_t i = 0; i < models.size(); ++i) {
    if (models[i].kind == ast::ModelKind::kAction) {
      analysis.summaries[i] = OutcomeSummary{program.infos()[i].outcomes, true};
    }
  }
  for (ast::ModelKind kind : {ast::ModelKind::kSkill, ast::ModelKind::kTask,
                              ast::ModelKind::kProcess}) {
    for (std::size_t i = 0; i < models.size(); ++i) {
      if (models[i].kind != kind) continue;
      if (redo != nullptr && !(*redo)[i]) {
        analysis.summaries[i] = previous->summaries[i];
        continue;
      }
      analysis.summaries[i] =
          NetAnalyzer(program, models[i], analysis, sink, broken.contains(models[i].file->file))
              .Run();
    }
  }
  return analysis;
}

}  // namespace

auto AnalyzeNets(const Program& program, DiagnosticSink& sink) -> NetAnalysis {
  return AnalyzeSome(program, sink, nullptr, nullptr);
}

auto AnalyzeNets(const Program& program, DiagnosticSink& sink, const NetAnalysis& previous,
                 const std::vector<bool>& redo) -> NetAnalysis {
  return AnalyzeSome(program, sink, &previous, &redo);
}

}  // namespace lr
