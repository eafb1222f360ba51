#include "analysis/markov_chain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

extern "C" {
#include <klu.h>
}

namespace lr {
namespace {

// Out-edges grouped by source (counting sort), so that every pass walks them in order.
struct Adjacency {
  std::vector<std::uint32_t> begin;  // transient + 1
  std::vector<std::uint32_t> order;  // edge indices
};

Adjacency BySource(const AbsorbingChain& chain) {
  Adjacency out;
  out.begin.assign(chain.transient + 1, 0);
  for (const auto& e : chain.edges) ++out.begin[e.from + 1];
  std::partial_sum(out.begin.begin(), out.begin.end(), out.begin.begin());
  out.order.resize(chain.edges.size());
  // Edges usually come grouped by source already (one net node after the other): then the
  // order is the identity and every pass walks the edges sequentially.
  const bool grouped = std::is_sorted(chain.edges.begin(), chain.edges.end(),
                                      [](const auto& a, const auto& b) { return a.from < b.from; });
  if (grouped) {
    std::iota(out.order.begin(), out.order.end(), 0u);
    return out;
  }
  std::vector<std::uint32_t> next(out.begin.begin(), out.begin.end() - 1);
  for (std::uint32_t i = 0; i < chain.edges.size(); ++i) out.order[next[chain.edges[i].from]++] = i;
  return out;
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
      const auto& e = chain.edges[out.order[k]];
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
  // Aᵀ = (I − Q)ᵀ in compressed columns: column i holds state i's out-edges (row j: −p), plus
  // the diagonal. Solving Aᵀ v = e_start gives the start row of N = A⁻¹.
  std::vector<int> Ap(static_cast<std::size_t>(m) + 1, 0);
  std::vector<int> Ai;
  std::vector<double> Ax;
  Ai.reserve(chain.edges.size() + static_cast<std::size_t>(m));
  Ax.reserve(Ai.capacity());
  std::vector<std::pair<int, double>> column;
  for (std::int32_t c = 0; c < m; ++c) {
    const std::uint32_t s = states[c];
    column.clear();
    column.push_back({c, 1.0});
    for (std::uint32_t k = out.begin[s]; k < out.begin[s + 1]; ++k) {
      const auto& e = chain.edges[out.order[k]];
      if (e.to_absorbing || e.p == 0 || index[e.to] < 0) continue;
      column.push_back({index[e.to], -e.p});
    }
    std::sort(column.begin(), column.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t k = 0; k < column.size(); ++k) {
      if (k > 0 && column[k].first == Ai.back()) {
        Ax.back() += column[k].second;  // two outcomes into one state
      } else {
        Ai.push_back(column[k].first);
        Ax.push_back(column[k].second);
      }
    }
    Ap[c + 1] = static_cast<int>(Ai.size());
  }
  klu_common common;
  klu_defaults(&common);
  // The defaults (BTF, then AMD per block, maximum-row scaling) were the fastest of the
  // orderings and scalings tried on generated nets (bench/README.md).
  klu_symbolic* symbolic = klu_analyze(m, Ap.data(), Ai.data(), &common);
  klu_numeric* numeric = symbolic ? klu_factor(Ap.data(), Ai.data(), Ax.data(), symbolic, &common)
                                  : nullptr;
  std::vector<double> v(static_cast<std::size_t>(m), 0.0);
  v[static_cast<std::size_t>(index[chain.start])] = 1.0;
  const bool ok = numeric != nullptr && common.status == KLU_OK &&
                  klu_solve(symbolic, numeric, m, 1, v.data(), &common) == 1;
  if (numeric) klu_free_numeric(&numeric, &common);
  if (symbolic) klu_free_symbolic(&symbolic, &common);
  if (!ok) {
    solution.error = common.status == KLU_SINGULAR ? "the system I - Q is singular"
                                                   : "KLU failed (status " +
                                                         std::to_string(common.status) + ")";
    return solution;
  }
  double cost = 0;
  for (std::int32_t c = 0; c < m; ++c) {
    const std::uint32_t s = states[c];
    const double visits = v[static_cast<std::size_t>(c)];
    solution.visits[s] = visits;
    if (!chain.cost.empty()) cost += visits * chain.cost[s];
    for (std::uint32_t k = out.begin[s]; k < out.begin[s + 1]; ++k) {
      const auto& e = chain.edges[out.order[k]];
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
