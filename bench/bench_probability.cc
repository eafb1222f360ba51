// The probabilistic analysis at scale: each folder is a `lr_gen_library --net-size N` output;
// the net is loaded and checked, then analysed (chain built and solved with KLU). At the net
// closest to 2,000 nodes the same system is also solved with a dense Eigen LU for comparison.
// Run bench/run_probability_bench.sh.
#include <Eigen/Dense>
#include <chrono>
#include <cstdio>
#include <string>

#include "analysis/markov_chain.h"
#include "analysis/probability.h"
#include "pipeline/check.h"

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Dense (I − Q)ᵀ v = e_start with Eigen's partial-pivoting LU; returns the seconds taken and the
// largest difference of the visits from the sparse solution.
std::pair<double, double> DenseSolve(const lr::AbsorbingChain& chain, const lr::ChainSolution& sparse) {
  const auto start = Clock::now();
  const Eigen::Index n = chain.transient;
  Eigen::MatrixXd At = Eigen::MatrixXd::Identity(n, n);
  for (const auto& e : chain.edges) {
    if (!e.to_absorbing) At(e.to, e.from) -= e.p;
  }
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  b[chain.start] = 1;
  const Eigen::VectorXd v = At.partialPivLu().solve(b);
  const double seconds = Seconds(start);
  double difference = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (sparse.visits[i] != 0) difference = std::max(difference, std::abs(v[i] - sparse.visits[i]));
  }
  return {seconds, difference};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: lr_bench_probability GENERATED_DIR…\n");
    return 2;
  }
  std::printf("| nodes | transitions | load + check | analysis (build + KLU) | KLU solve alone | system size | "
              "dense Eigen LU | max difference |\n|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  lr::AbsorbingChain last;
  for (int a = 1; a < argc; ++a) {
    const std::string dir = argv[a];
    auto t = Clock::now();
    auto run = lr::RunCheck(lr::CheckOptionsFor({dir + "/scale"}, {dir}));
    const double t_load = Seconds(t);
    const lr::ModelSymbol* net = nullptr;
    for (const lr::ModelSymbol& model : run->symbols->models()) {
      if (model.kind == lr::ast::ModelKind::kSkill) net = &model;
    }
    if (net == nullptr) {
      std::fprintf(stderr, "%s: no scale net\n", dir.c_str());
      return 2;
    }
    lr::DiagnosticSink sink;
    t = Clock::now();
    lr::ProbabilityAnalysis analysis(*run->program, sink, {});
    const lr::NetProbabilities& result = analysis.Analyze(*net);
    const double t_analysis = Seconds(t);
    if (!result.solved) {
      std::fprintf(stderr, "%s: %s\n", dir.c_str(), result.error.c_str());
      return 1;
    }
    const lr::AbsorbingChain chain = analysis.ChainOf(*net);
    t = Clock::now();
    const lr::ChainSolution solution = lr::SolveChain(chain);
    const double t_solve = Seconds(t);
    std::string dense = "-", difference = "-";
    if (chain.transient <= 5000) {
      const auto [seconds, diff] = DenseSolve(chain, solution);
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%.3f s", seconds);
      dense = buffer;
      std::snprintf(buffer, sizeof buffer, "%.1e", diff);
      difference = buffer;
    }
    std::printf("| %u | %zu | %.2f s | %.3f s | %.3f s | %u | %s | %s |\n", chain.transient,
                chain.edges.size(), t_load, t_analysis, t_solve, solution.system_size, dense.c_str(),
                difference.c_str());
    last = chain;
  }
  // A million nodes: a generated net of that size is a 270 MB file, over the frontend's 64 MiB
  // cap, so ten copies of the largest chain are put in series in memory (its first outcome
  // leads to the next copy's start) and solved as one system.
  if (last.transient >= 100'000) {
    lr::AbsorbingChain big;
    constexpr std::uint32_t kCopies = 10;
    big.transient = last.transient * kCopies;
    big.absorbing = last.absorbing;
    big.start = last.start;
    big.edges.reserve(last.edges.size() * kCopies);
    for (std::uint32_t c = 0; c < kCopies; ++c) {
      const std::uint32_t offset = c * last.transient;
      for (const auto& e : last.edges) {
        if (e.to_absorbing && e.to == 0 && c + 1 < kCopies) {
          big.edges.push_back({e.from + offset, last.start + offset + last.transient, false, e.p});
        } else if (e.to_absorbing) {
          big.edges.push_back({e.from + offset, e.to, true, e.p});
        } else {
          big.edges.push_back({e.from + offset, e.to + offset, false, e.p});
        }
      }
    }
    for (int repeat = 0; repeat < 3; ++repeat) {
      const auto t = Clock::now();
      const lr::ChainSolution solution = lr::SolveChain(big);
      const double seconds = Seconds(t);
      double total = solution.livelock;
      for (double p : solution.absorption) total += p;
      std::printf("| %u (10 × %u in series) | %zu | - | - | %.3f s | %u | - | mass %.12f |\n",
                  big.transient, last.transient, big.edges.size(), seconds, solution.system_size, total);
    }
  }
  return 0;
}
