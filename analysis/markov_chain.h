#pragma once
/// An absorbing discrete-time Markov chain and its exact solution with a sparse LU (SuiteSparse
/// KLU): from the start state, the expected number of visits of every transient state
/// (N = (I − Q)⁻¹, its start row), the probability of ending in each absorbing state (N R) and
/// the expected accumulated cost (N c). One solve with Aᵀ = (I − Q)ᵀ gives all three. It goes
/// by strongly connected components in topological order (A is block triangular in that order):
/// a one-state component is a division, larger ones are factorised with KLU, in parallel.

#include <cstdint>
#include <string>
#include <vector>

namespace lr {

struct AbsorbingChain {
  std::uint32_t transient = 0;  // states 0 … transient-1
  std::uint32_t absorbing = 0;  // absorbing states 0 … absorbing-1
  std::uint32_t start = 0;      // a transient state
  struct Edge {
    std::uint32_t from;  // transient
    std::uint32_t to;    // transient, or absorbing when `to_absorbing`
    bool to_absorbing;
    double p;
  };
  std::vector<Edge> edges;
  std::vector<double> cost;  // per visit of each transient state (empty: zero)
};

struct ChainSolution {
  bool solved = false;
  std::string error;               // when not solved
  std::vector<double> visits;      // expected visits from the start, per transient state
  std::vector<double> absorption;  // probability of ending in each absorbing state
  /// Probability of reaching states from which no absorbing state can be reached (a livelock:
  /// the chain runs forever there). Those states are left out of the linear system.
  double livelock = 0;
  /// Expected cost until absorption; +infinity when `livelock` is not zero.
  double expected_cost = 0;
  std::uint32_t system_size = 0;   // transient states in the solved system
};

ChainSolution SolveChain(const AbsorbingChain& chain);

}  // namespace lr
