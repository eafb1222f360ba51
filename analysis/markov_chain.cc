#include "analysis/markov_chain.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <thread>

extern "C" {
#include <klu.h>
}

namespace lr {
namespace {

// Out-edges grouped by source (counting sort), so that every pass walks them in order.
struct Adjacency {
  std::vector<std::uint32_t> begin;  // transient + 1
  std::vector<std::uint32_t> order;  // edge indices; empty when the edges are grouped already
  const AbsorbingChain::Edge& Edge(const AbsorbingChain& chain, std::uint32_t k) const {
    return chain.edges[order.empty() ? k : order[k]];
  }
};

Adjacency BySource(const AbsorbingChain& chain) {
  Adjacency out;
  out.begin.assign(chain.transient + 1, 0);
  for (const auto& e : chain.edges) ++out.begin[e.from + 1];
  std::partial_sum(out.begin.begin(), out.begin.end(), out.begin.begin());
  // Edges usually come grouped by source already (one net node after the other): then every
  // pass walks them in place, and a million-state chain needs no index array.
  const bool grouped = std::is_sorted(chain.edges.begin(), chain.edges.end(),
                                      [](const auto& a, const auto& b) { return a.from < b.from; });
  if (grouped) return out;
  out.order.resize(chain.edges.size());
  std::vector<std::uint32_t> next(out.begin.begin(), out.begin.end() - 1);
  for (std::uint32_t i = 0; i < chain.edges.size(); ++i) out.order[next[chain.edges[i].from]++] = i;
  return out;
}

// The linear system's graph: the system states (reached and live, renumbered 0 … m-1) and their
// edges to other system states, grouped by source.
struct SystemGraph {
  std::uint32_t size = 0;
  std::vector<std::uint32_t> begin;  // size + 1
  std::vector<std::uint32_t> to;
  std::vector<double> p;
};

SystemGraph SystemEdges(const AbsorbingChain& chain, const Adjacency& out,
                        const std::vector<std::uint32_t>& states, const std::vector<std::int32_t>& index) {
  SystemGraph graph;
  graph.size = static_cast<std::uint32_t>(states.size());
  graph.begin.assign(graph.size + 1, 0);
  graph.to.reserve(chain.edges.size());
  graph.p.reserve(chain.edges.size());
  for (std::uint32_t c = 0; c < graph.size; ++c) {
    const std::uint32_t s = states[c];
    for (std::uint32_t k = out.begin[s]; k < out.begin[s + 1]; ++k) {
      const auto& e = out.Edge(chain, k);
      if (e.to_absorbing || e.p == 0 || index[e.to] < 0) continue;
      graph.to.push_back(static_cast<std::uint32_t>(index[e.to]));
      graph.p.push_back(e.p);
    }
    graph.begin[c + 1] = static_cast<std::uint32_t>(graph.to.size());
  }
  return graph;
}

// Strongly connected components in topological order: every edge leads into its own component
// or a later one. I − Q is block triangular in this order, so each component is a system of its
// own once the visits flowing in from earlier components are known.
struct Components {
  std::vector<std::uint32_t> begin;   // per component, into `states`; count + 1
  std::vector<std::uint32_t> states;  // system states, grouped by component
  std::vector<std::uint32_t> of;      // component of each system state
};

// Tarjan's algorithm without recursion (a million-state chain would overflow the stack). It
// completes components sinks first; they are numbered backwards so the result is topological.
Components TopologicalComponents(const SystemGraph& graph) {
  const std::uint32_t n = graph.size;
  constexpr std::uint32_t kUnvisited = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> order(n, kUnvisited), low(n), next_edge(n);
  std::vector<std::uint32_t> completed(n, kUnvisited);  // completion rank of the component
  std::vector<std::uint32_t> stack, call;
  std::vector<std::uint32_t> finished;  // states in completion order, component by component
  std::vector<std::uint32_t> sizes;     // component sizes in completion order
  finished.reserve(n);
  std::uint32_t counter = 0;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (order[root] != kUnvisited) continue;
    order[root] = low[root] = counter++;
    next_edge[root] = graph.begin[root];
    stack.push_back(root);
    call.push_back(root);
    while (!call.empty()) {
      const std::uint32_t s = call.back();
      if (next_edge[s] < graph.begin[s + 1]) {
        const std::uint32_t t = graph.to[next_edge[s]++];
        if (order[t] == kUnvisited) {
          order[t] = low[t] = counter++;
          next_edge[t] = graph.begin[t];
          stack.push_back(t);
          call.push_back(t);
        } else if (completed[t] == kUnvisited) {
          low[s] = std::min(low[s], order[t]);
        }
        continue;
      }
      call.pop_back();
      if (!call.empty()) low[call.back()] = std::min(low[call.back()], low[s]);
      if (low[s] != order[s]) continue;
      const auto rank = static_cast<std::uint32_t>(sizes.size());
      const std::size_t before = finished.size();
      std::uint32_t t;
      do {
        t = stack.back();
        stack.pop_back();
        completed[t] = rank;
        finished.push_back(t);
      } while (t != s);
      sizes.push_back(static_cast<std::uint32_t>(finished.size() - before));
    }
  }
  Components components;
  const auto count = static_cast<std::uint32_t>(sizes.size());
  components.begin.assign(count + 1, 0);
  for (std::uint32_t c = 0; c < count; ++c) components.begin[c + 1] = components.begin[c] + sizes[count - 1 - c];
  components.states.resize(n);
  components.of.resize(n);
  std::size_t at = 0;
  for (std::uint32_t rank = 0; rank < count; ++rank) {
    const std::uint32_t c = count - 1 - rank;
    std::copy_n(finished.begin() + static_cast<std::ptrdiff_t>(at), sizes[rank],
                components.states.begin() + components.begin[c]);
    at += sizes[rank];
  }
  for (std::uint32_t c = 0; c < count; ++c) {
    for (std::uint32_t k = components.begin[c]; k < components.begin[c + 1]; ++k) {
      components.of[components.states[k]] = c;
    }
  }
  return components;
}

// The KLU factorisation of one component's block of (I − Q)ᵀ.
struct BlockFactor {
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;
  int status = KLU_OK;
};

// Column i of the block of Aᵀ = (I − Q)ᵀ holds member i's edges inside the component (row j:
// −p) and the diagonal; `local` numbers the members 0 … k-1 (each block writes only its own).
BlockFactor FactorBlock(const SystemGraph& graph, const Components& components, std::uint32_t c,
                        std::vector<std::int32_t>& local) {
  const std::uint32_t first = components.begin[c];
  const auto k = static_cast<std::int32_t>(components.begin[c + 1] - first);
  for (std::int32_t i = 0; i < k; ++i) local[components.states[first + i]] = i;
  std::vector<int> Ap(static_cast<std::size_t>(k) + 1, 0), Ai;
  std::vector<double> Ax;
  std::vector<std::pair<int, double>> column;
  for (std::int32_t i = 0; i < k; ++i) {
    const std::uint32_t s = components.states[first + i];
    column.clear();
    column.push_back({i, 1.0});
    for (std::uint32_t e = graph.begin[s]; e < graph.begin[s + 1]; ++e) {
      if (components.of[graph.to[e]] == c) column.push_back({local[graph.to[e]], -graph.p[e]});
    }
    std::sort(column.begin(), column.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t j = 0; j < column.size(); ++j) {
      if (j > 0 && column[j].first == Ai.back()) {
        Ax.back() += column[j].second;  // two outcomes into one state
      } else {
        Ai.push_back(column[j].first);
        Ax.push_back(column[j].second);
      }
    }
    Ap[static_cast<std::size_t>(i) + 1] = static_cast<int>(Ai.size());
  }
  klu_common common;
  klu_defaults(&common);
  // The block is irreducible already, so KLU's own block-triangular search would find nothing;
  // AMD ordering and maximum-row scaling as by default.
  common.btf = 0;
  BlockFactor factor;
  factor.symbolic = klu_analyze(k, Ap.data(), Ai.data(), &common);
  if (factor.symbolic != nullptr) {
    factor.numeric = klu_factor(Ap.data(), Ai.data(), Ax.data(), factor.symbolic, &common);
  }
  factor.status = common.status;
  return factor;
}

// Solves Aᵀ v = e_start component by component in topological order: the visits flowing into a
// component from earlier ones are its right-hand side. A component of one state is a division;
// larger ones are factorised with KLU first, in parallel, because they do not depend on each
// other until the substitution. Returns an error message, or empty.
std::string SolveByComponents(const SystemGraph& graph, const Components& components,
                              std::int32_t start, std::vector<double>& v) {
  const std::uint32_t n = graph.size;
  const auto count = static_cast<std::uint32_t>(components.begin.size() - 1);
  std::vector<std::uint32_t> blocks;  // components of more than one state, largest first
  std::size_t block_states = 0;
  for (std::uint32_t c = 0; c < count; ++c) {
    if (components.begin[c + 1] - components.begin[c] > 1) {
      blocks.push_back(c);
      block_states += components.begin[c + 1] - components.begin[c];
    }
  }
  std::stable_sort(blocks.begin(), blocks.end(), [&](std::uint32_t a, std::uint32_t b) {
    return components.begin[a + 1] - components.begin[a] > components.begin[b + 1] - components.begin[b];
  });
  std::vector<BlockFactor> factors(count);
  std::vector<std::int32_t> local(n, -1);
  {
    // Threads only pay for themselves on large systems; each factorisation is the same whichever
    // thread computes it, so the result does not depend on the schedule.
    constexpr std::size_t kStatesPerThread = 50'000;
    static const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());  // read once
    const auto workers = static_cast<unsigned>(
        std::min<std::size_t>({hardware, blocks.size(), 1 + block_states / kStatesPerThread}));
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t b = next++; b < blocks.size(); b = next++) {
        factors[blocks[b]] = FactorBlock(graph, components, blocks[b], local);
      }
    };
    std::vector<std::thread> threads;
    for (unsigned w = 1; w < workers; ++w) threads.emplace_back(work);
    work();
    for (auto& thread : threads) thread.join();
  }
  std::string error;
  std::vector<double> rhs(n, 0.0), block_v;
  rhs[static_cast<std::size_t>(start)] = 1.0;
  v.assign(n, 0.0);
  klu_common common;
  klu_defaults(&common);
  for (std::uint32_t c = 0; c < count && error.empty(); ++c) {
    const std::uint32_t first = components.begin[c], last = components.begin[c + 1];
    if (last - first == 1) {
      const std::uint32_t s = components.states[first];
      double self = 0;  // a state that may repeat itself: 1 / (1 − p) visits per entry
      for (std::uint32_t e = graph.begin[s]; e < graph.begin[s + 1]; ++e) {
        if (graph.to[e] == s) self += graph.p[e];
      }
      if (self >= 1) {
        error = "the system I - Q is singular";
      } else {
        v[s] = rhs[s] / (1 - self);
      }
    } else {
      BlockFactor& factor = factors[c];
      block_v.clear();
      for (std::uint32_t k = first; k < last; ++k) block_v.push_back(rhs[components.states[k]]);
      if (factor.numeric == nullptr || factor.status != KLU_OK ||
          klu_solve(factor.symbolic, factor.numeric, static_cast<std::int32_t>(last - first), 1,
                    block_v.data(), &common) != 1) {
        error = factor.status == KLU_SINGULAR ? "the system I - Q is singular"
                                              : "KLU failed (status " + std::to_string(factor.status) + ")";
      } else {
        for (std::uint32_t k = first; k < last; ++k) v[components.states[k]] = block_v[k - first];
      }
    }
    // The visits leave the component along its outgoing edges into later components.
    for (std::uint32_t k = first; k < last; ++k) {
      const std::uint32_t s = components.states[k];
      for (std::uint32_t e = graph.begin[s]; e < graph.begin[s + 1]; ++e) {
        if (components.of[graph.to[e]] != c) rhs[graph.to[e]] += graph.p[e] * v[s];
      }
    }
  }
  for (BlockFactor& factor : factors) {
    if (factor.numeric) klu_free_numeric(&factor.numeric, &common);
    if (factor.symbolic) klu_free_symbolic(&factor.symbolic, &common);
  }
  return error;
}

}  // namespace

ChainSolution SolveChain(const AbsorbingChain& chain) {
  ChainSolution solution;
  const std::uint32_t n = chain.transient;
  solution.absorption.assign(chain.absorbing, 0.0);
  solution.visits.assign(n, 0.0);
  if (n == 0 || chain.start >= n) {
    solution.error = "the chain has no start state";
    return solution;
  }
  const Adjacency out = BySource(chain);
  // Reachable from the start (forward), and able to reach absorption (backward).
  std::vector<char> reached(n, 0), live(n, 0);
  std::vector<std::uint32_t> work{chain.start};
  reached[chain.start] = 1;
  while (!work.empty()) {
    const std::uint32_t s = work.back();
    work.pop_back();
    for (std::uint32_t k = out.begin[s]; k < out.begin[s + 1]; ++k) {
      const auto& e = out.Edge(chain, k);
      if (e.to_absorbing || e.p <= 0 || reached[e.to]) continue;
      reached[e.to] = 1;
      work.push_back(e.to);
    }
  }
  {
    std::vector<std::uint32_t> in_begin(n + 1, 0), in_from;
    for (const auto& e : chain.edges) {
      if (!e.to_absorbing && e.p > 0) ++in_begin[e.to + 1];
    }
    std::partial_sum(in_begin.begin(), in_begin.end(), in_begin.begin());
    in_from.resize(in_begin[n]);
    std::vector<std::uint32_t> next(in_begin.begin(), in_begin.end() - 1);
    for (const auto& e : chain.edges) {
      if (!e.to_absorbing && e.p > 0) in_from[next[e.to]++] = e.from;
    }
    for (const auto& e : chain.edges) {
      if (e.to_absorbing && e.p > 0 && !live[e.from]) {
        live[e.from] = 1;
        work.push_back(e.from);
      }
    }
    while (!work.empty()) {
      const std::uint32_t s = work.back();
      work.pop_back();
      for (std::uint32_t k = in_begin[s]; k < in_begin[s + 1]; ++k) {
        if (!live[in_from[k]]) {
          live[in_from[k]] = 1;
          work.push_back(in_from[k]);
        }
      }
    }
  }
  if (!live[chain.start]) {
    solution.solved = true;
    solution.livelock = 1;
    solution.expected_cost = std::numeric_limits<double>::infinity();
    return solution;
  }
  // The system: states reached and live, renumbered.
  std::vector<std::int32_t> index(n, -1);
  std::vector<std::uint32_t> states;
  for (std::uint32_t s = 0; s < n; ++s) {
    if (reached[s] && live[s]) {
      index[s] = static_cast<std::int32_t>(states.size());
      states.push_back(s);
    }
  }
  const auto m = static_cast<std::int32_t>(states.size());
  solution.system_size = static_cast<std::uint32_t>(m);
  const SystemGraph graph = SystemEdges(chain, out, states, index);
  const Components components = TopologicalComponents(graph);
  std::vector<double> v;
  if (std::string error = SolveByComponents(graph, components, index[chain.start], v); !error.empty()) {
    solution.error = std::move(error);
    return solution;
  }
  double cost = 0;
  for (std::int32_t c = 0; c < m; ++c) {
    const std::uint32_t s = states[c];
    const double visits = v[static_cast<std::size_t>(c)];
    solution.visits[s] = visits;
    if (!chain.cost.empty()) cost += visits * chain.cost[s];
    for (std::uint32_t k = out.begin[s]; k < out.begin[s + 1]; ++k) {
      const auto& e = out.Edge(chain, k);
      if (e.to_absorbing) {
        solution.absorption[e.to] += visits * e.p;
      } else if (index[e.to] < 0) {
        solution.livelock += visits * e.p;
      }
    }
  }
  solution.solved = true;
  solution.expected_cost =
      solution.livelock > 1e-12 ? std::numeric_limits<double>::infinity() : cost;
  return solution;
}

}  // namespace lr
