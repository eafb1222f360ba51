// The probabilistic analysis against closed forms (Knuth–Yao's die, geometric retries), against
// the flattened chain of the statechart, and against a seeded Monte Carlo run on random nets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "analysis/markov_chain.h"
#include "analysis/probability.h"
#include "analysis/statechart.h"
#include "pipeline/check.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
const std::string kModels = std::string(LR_SOURCE_DIR) + "/tests/analysis/models";

struct Loaded {
  std::unique_ptr<CheckRun> run;
  const ModelSymbol* Model(const std::string& name) const {
    for (const ModelSymbol& model : run->symbols->models()) {
      if (model.name == name) return &model;
    }
    return nullptr;
  }
};

Loaded Load(const std::string& folder, const std::string& root) {
  return Loaded{RunCheck(CheckOptionsFor({folder}, {root}))};
}

double Outcome(const NetProbabilities& r, const std::string& name) {
  for (const auto& [outcome, p] : r.outcomes) {
    if (outcome == name) return p;
  }
  return -1;
}

double Runs(const NetProbabilities& r, const std::string& action) {
  for (const auto& [name, count] : r.executions) {
    if (name == action) return count;
  }
  return 0;
}

TEST(Probability, KnuthYaoDieIsExactlyFair) {
  const Loaded loaded = Load(kModels + "/prob", kModels);
  DiagnosticSink sink;
  ProbabilityAnalysis analysis(*loaded.run->program, sink, {});
  const NetProbabilities& die = analysis.Analyze(*loaded.Model("Die"));
  ASSERT_TRUE(die.solved) << die.error;
  for (const char* face : {"one", "two", "three", "four", "five", "six"}) {
    // PRISM's iterative default gives 0.16666650772 (an error of 1.6e-7); the LU is exact.
    EXPECT_NEAR(Outcome(die, face), 1.0 / 6, 1e-12) << face;
  }
  EXPECT_NEAR(Runs(die, "prob.Flip"), 11.0 / 3, 1e-12);  // expected coin flips
  EXPECT_NEAR(die.expected_time, 11.0 / 3, 1e-12);       // one second per flip
  EXPECT_EQ(die.stuck, 0);
  EXPECT_EQ(die.livelock, 0);
}

TEST(Probability, GeometricRetryTakesOneOverPTries) {
  const Loaded loaded = Load(kModels + "/prob", kModels);
  DiagnosticSink sink;
  ProbabilityAnalysis analysis(*loaded.run->program, sink, {});
  const NetProbabilities& retry = analysis.Analyze(*loaded.Model("Retry"));
  EXPECT_NEAR(Outcome(retry, "done"), 1, 1e-12);
  EXPECT_NEAR(Runs(retry, "prob.Try"), 1 / 0.3, 1e-12);
  EXPECT_NEAR(retry.expected_time, 2 / 0.3, 1e-12);
}

TEST(Probability, UnhandledOutcomesAndLivelocksAreMassThatNeverFinishes) {
  const Loaded loaded = Load(kModels + "/prob", kModels);
  DiagnosticSink sink;
  ProbabilityAnalysis analysis(*loaded.run->program, sink, {});
  const NetProbabilities& leaky = analysis.Analyze(*loaded.Model("Leaky"));
  ASSERT_TRUE(leaky.solved);
  EXPECT_NEAR(Outcome(leaky, "done"), 0.25, 1e-12);
  EXPECT_NEAR(leaky.stuck, 0.25, 1e-12);     // drop:tails (LR404)
  EXPECT_NEAR(leaky.livelock, 0.5, 1e-12);  // spin (LR407)
  EXPECT_TRUE(std::isinf(leaky.expected_time));
}

// The flattened chain: one state per action instance of the statechart, outcomes followed up
// through final states, solved as one chain.
struct Flattened {
  std::map<std::string, double> outcomes;
  double stuck = 0, time = 0, runs = 0;
};

Flattened Flatten(const Program& program, const ModelSymbol& root, ProbabilityAnalysis& analysis) {
  const Statechart chart = BuildStatechart(program, root);
  std::map<int, std::uint32_t> index;
  std::vector<int> simple;
  for (std::size_t s = 0; s < chart.states.size(); ++s) {
    if (chart.states[s].kind == StatechartState::Kind::kSimple) {
      index[static_cast<int>(s)] = static_cast<std::uint32_t>(simple.size());
      simple.push_back(static_cast<int>(s));
    }
  }
  auto path_of = [&](int s) {
    std::string path;
    for (; s >= 0; s = chart.states[s].parent) path = chart.states[s].name + (path.empty() ? "" : "/") + path;
    return path;
  };
  auto descend = [&](int s) {
    while (chart.states[s].kind == StatechartState::Kind::kComposite) s = chart.states[s].initial;
    return s;
  };
  const ModelInfo& root_info = program.info(&root);
  AbsorbingChain chain;
  chain.transient = static_cast<std::uint32_t>(simple.size());
  chain.absorbing = static_cast<std::uint32_t>(root_info.outcomes.size()) + 1;  // + stuck
  chain.start = index.at(descend(0));
  for (const int s : simple) {
    const auto& action = *chart.states[s].model;
    const auto& action_ast = std::get<ast::Action>(action.file->model);
    chain.cost.resize(simple.size());
    chain.cost[index[s]] = action_ast.duration ? std::get<ast::QuantityLiteral>(action_ast.duration->node).value_in_si : 0;
    for (const auto& [outcome, p] : analysis.ActionDistribution(action, path_of(s))) {
      int from = s;
      std::string o = outcome;
      bool done = false;
      while (!done) {
        const StatechartTransition* taken = nullptr;
        for (const auto& t : chart.transitions) {
          if (t.source == from && t.outcome == o && taken == nullptr) taken = &t;
        }
        if (taken == nullptr) {
          chain.edges.push_back({index[s], chain.absorbing - 1, true, p});
          done = true;
        } else if (chart.states[taken->target].kind == StatechartState::Kind::kFinal) {
          from = chart.states[taken->target].parent;
          o = chart.states[taken->target].name;
          if (from == 0) {
            const auto k = std::find(root_info.outcomes.begin(), root_info.outcomes.end(), o) -
                           root_info.outcomes.begin();
            chain.edges.push_back({index[s], static_cast<std::uint32_t>(k), true, p});
            done = true;
          }
        } else {
          chain.edges.push_back({index[s], index.at(descend(taken->target)), false, p});
          done = true;
        }
      }
    }
  }
  const ChainSolution solution = SolveChain(chain);
  Flattened flat;
  for (std::size_t k = 0; k < root_info.outcomes.size(); ++k) {
    flat.outcomes[root_info.outcomes[k]] = solution.absorption[k];
  }
  flat.stuck = solution.absorption.back();
  flat.time = solution.expected_cost;
  for (double v : solution.visits) flat.runs += v;
  return flat;
}

TEST(Probability, CompositionAcrossLayersEqualsTheFlattenedChain) {
  const std::pair<std::string, std::string> cases[] = {
      {kModels + "/prob", "TwoDice"},
      {std::string(LR_SOURCE_DIR) + "/models/assembly", "ScrewAssembly"},
      {std::string(LR_SOURCE_DIR) + "/models/assembly", "PlugSafetySockets"},
  };
  for (const auto& [folder, name] : cases) {
    const Loaded loaded = Load(folder, folder == kModels + "/prob" ? kModels : std::string(LR_SOURCE_DIR) + "/models");
    const ModelSymbol* root = loaded.Model(name);
    ASSERT_NE(root, nullptr) << name;
    DiagnosticSink sink;
    ProbabilityAnalysis analysis(*loaded.run->program, sink, {});
    const NetProbabilities& composed = analysis.Analyze(*root);
    ASSERT_TRUE(composed.solved) << name << ": " << composed.error;
    const Flattened flat = Flatten(*loaded.run->program, *root, analysis);
    for (const auto& [outcome, p] : composed.outcomes) EXPECT_NEAR(p, flat.outcomes.at(outcome), 1e-12) << name;
    EXPECT_NEAR(composed.stuck, flat.stuck, 1e-12) << name;
    EXPECT_NEAR(composed.expected_time, flat.time, 1e-9) << name;
    double runs = 0;
    for (const auto& [action, count] : composed.executions) runs += count;
    EXPECT_NEAR(runs, flat.runs, 1e-9) << name;
  }
}

// Random nets, written as models: the solution against a seeded Monte Carlo run of the net.
TEST(Probability, RandomNetsAgreeWithMonteCarloWithinFourStandardErrors) {
  const fs::path dir = fs::temp_directory_path() / "lr-probability-random";
  std::mt19937_64 rng(20261214);
  for (int net_index = 0; net_index < 12; ++net_index) {
    fs::remove_all(dir);
    fs::create_directories(dir / "rnd");
    std::ofstream(dir / "rnd" / "Api.cd") << "package rnd;\n\n<<robot>> classdiagram Api {\n"
                                          << "  interface Dev {\n    void act();\n  }\n}\n";
    // Three actions with 1–3 exits and random likelihoods.
    std::vector<std::vector<double>> likelihoods;
    for (int a = 0; a < 3; ++a) {
      const int exits = 1 + static_cast<int>(rng() % 3);
      std::vector<double> p(exits);
      double sum = 0;
      for (double& x : p) sum += (x = 0.05 + static_cast<double>(rng() % 1000) / 1000.0);
      std::ofstream file(dir / "rnd" / ("A" + std::to_string(a) + ".action"));
      file << "package rnd;\n\naction A" << a << " {\n  parameters {\n    Dev dev;\n  }\n"
           << "  execution {\n    dev.act();\n  }\n";
      double written = 0;
      for (int e = 0; e < exits; ++e) {
        p[e] /= sum;
        char buffer[64];
        // The last likelihood takes the rest, so that the written values sum to 1 exactly.
        std::snprintf(buffer, sizeof buffer, "%.17g", e + 1 == exits ? 1 - written : p[e]);
        written += std::stod(buffer);
        p[e] = std::stod(buffer);
        file << "  exit o" << e << " (p = " << buffer << "): true;\n";
      }
      file << "  duration " << (a + 1) << " s;\n}\n";
      likelihoods.push_back(p);
    }
    const int nodes = 3 + static_cast<int>(rng() % 6);
    std::vector<int> model(nodes);
    std::ofstream net(dir / "rnd" / "Net.skill");
    net << "package rnd;\n\nskill Net {\n  outcomes win, lose;\n\n";
    for (int n = 0; n < nodes; ++n) {
      model[n] = static_cast<int>(rng() % 3);
      net << "  A" << model[n] << " n" << n << ";\n";
    }
    net << "\n  start -> n0;\n";
    // Targets: another node (index), or win (-1) / lose (-2); some outcomes left unhandled (-3).
    std::vector<std::vector<int>> target(nodes);
    for (int n = 0; n < nodes; ++n) {
      for (std::size_t e = 0; e < likelihoods[model[n]].size(); ++e) {
        const int roll = static_cast<int>(rng() % 10);
        const int t = roll < 6 ? static_cast<int>(rng() % nodes) : roll < 8 ? -1 : roll < 9 ? -2 : -3;
        target[n].push_back(t);
        if (t == -3) continue;
        net << "  n" << n << ":o" << e << " -> " << (t == -1 ? "win" : t == -2 ? "lose" : "n" + std::to_string(t))
            << ";\n";
      }
    }
    net << "}\n";
    net.close();
    const Loaded loaded = Load(dir.string(), dir.string());
    DiagnosticSink sink;
    ProbabilityAnalysis analysis(*loaded.run->program, sink, {});
    const NetProbabilities& exact = analysis.Analyze(*loaded.Model("Net"));
    ASSERT_TRUE(exact.solved) << exact.error;
    // Monte Carlo: walk the net, sampling each action's outcome.
    constexpr int kSamples = 20000;
    int win = 0, lose = 0, stuck = 0, forever = 0;
    for (int s = 0; s < kSamples; ++s) {
      int at = 0;
      for (int step = 0;; ++step) {
        if (step == 5000) {
          ++forever;
          break;
        }
        const auto& p = likelihoods[model[at]];
        double u = std::uniform_real_distribution<double>(0, 1)(rng);
        std::size_t e = 0;
        while (e + 1 < p.size() && u >= p[e]) u -= p[e++];
        const int t = target[at][e];
        if (t == -1) { ++win; break; }
        if (t == -2) { ++lose; break; }
        if (t == -3) { ++stuck; break; }
        at = t;
      }
    }
    auto agrees = [&](double p, int count, const char* what) {
      const double estimate = static_cast<double>(count) / kSamples;
      const double se = std::sqrt(std::max(p * (1 - p), 1e-12) / kSamples);
      EXPECT_LE(std::abs(estimate - p), 4 * se + 1e-9)
          << "net " << net_index << " " << what << ": exact " << p << ", Monte Carlo " << estimate;
    };
    agrees(Outcome(exact, "win"), win, "win");
    agrees(Outcome(exact, "lose"), lose, "lose");
    agrees(exact.stuck, stuck, "stuck");
    agrees(exact.livelock, forever, "never finishes");
  }
  fs::remove_all(dir);
}

TEST(Probability, OutcomeStatisticsAreLaplaceSmoothed) {
  const Loaded loaded = Load(kModels + "/prob", kModels);
  SourceManager& sources = loaded.run->models.sources;
  const FileId file = sources.Add("stats.csv",
                                  "path,outcome,count\n"
                                  "Retry/attempt,ok,8\n"
                                  "Retry/attempt,fail,0\n"
                                  "Retry/attempt,nonsense,3\n"
                                  "not a line\n");
  DiagnosticSink sink;
  const OutcomeStats stats = ParseOutcomeStats(sources, file, sink);
  ProbabilityOptions options;
  options.stats = &stats;
  ProbabilityAnalysis analysis(*loaded.run->program, sink, options);
  const NetProbabilities& retry = analysis.Analyze(*loaded.Model("Retry"));
  // p(ok) = (8 + 1) / (8 + 2): nine tries of ten succeed, so 10/9 tries are expected.
  EXPECT_NEAR(Runs(retry, "prob.Try"), 10.0 / 9, 1e-12);
  std::vector<std::string> codes;
  for (const Diagnostic& d : sink.diagnostics()) codes.emplace_back(Info(d.code).name);
  EXPECT_EQ(codes, (std::vector<std::string>{"LR504", "LR504"}));  // the bad line, `nonsense`
  // Another instance of the same model keeps the declared likelihoods.
  const NetProbabilities& twice = analysis.Analyze(*loaded.Model("TwoDice"));
  EXPECT_NEAR(Runs(twice, "prob.Try"), 1 / 0.3, 1e-12);
}

// `analyze --workcell` simulates every requested net as a root, and a task run on its own
// (its poses unbound) measures nothing: a net that a simulated net uses takes the durations of
// its instances in that net's runs, so that its expected time comes from the same timing data.
TEST(Probability, SubNetsTakeTheirDurationsFromTheRunsOfTheNetsThatUseThem) {
  const Loaded loaded = Load(kModels + "/prob", kModels);
  const std::map<std::string, double> measured = {
      {"TwoDice/warmUp/attempt", 5},  // in TwoDice's run
      {"TwoDice/first/s0", 1},        // the two instances of Die differ
      {"TwoDice/second/s0", 3},
      {"Retry/attempt", 0},  // Retry run on its own
      {"Die/s0", 0},
  };
  ProbabilityOptions options;
  options.simulated_durations = &measured;
  DiagnosticSink sink;
  ProbabilityAnalysis analysis(*loaded.run->program, sink, options);
  const NetProbabilities& retry = analysis.Analyze(*loaded.Model("Retry"));
  ASSERT_TRUE(retry.solved) << retry.error;
  EXPECT_NEAR(retry.expected_time, 5 / 0.3, 1e-9);  // 1/0.3 tries of 5 s, not of 0 s
  EXPECT_EQ(retry.durations_simulated, 1u);
  // Die: s0 runs once, at the mean over its instances (2 s); the 8/3 other flips take 1 s.
  const NetProbabilities& die = analysis.Analyze(*loaded.Model("Die"));
  EXPECT_NEAR(die.expected_time, 2 + 8.0 / 3, 1e-9);
  EXPECT_EQ(die.durations_simulated, 1u);
  EXPECT_EQ(die.durations_declared, 6u);
  // The top-level net keeps its own: warm-up, then `first` 6/5 times (it repeats on six), then
  // `second` when `first` ends low (3/5), each instance with its own s0.
  const NetProbabilities& two = analysis.Analyze(*loaded.Model("TwoDice"));
  EXPECT_NEAR(two.expected_time, 5 / 0.3 + 6.0 / 5 * (11.0 / 3) + 0.6 * (11.0 / 3 + 2), 1e-9);
  EXPECT_TRUE(sink.diagnostics().empty());
}

// `success_outcomes = ["high"]` names an outcome of TwoDice only: Die, which declares none of
// the listed outcomes, succeeds with its first declared outcome, as without a list; so does
// Retry, whose own table names no outcome it has.
TEST(Probability, NetsThatDeclareNoListedSuccessOutcomeSucceedWithTheirFirst) {
  const Loaded loaded = Load(kModels + "/prob", kModels);
  ProbabilityOptions options;
  options.default_success = {"high"};
  options.success_by_model["Retry"] = {"seven"};
  DiagnosticSink sink;
  ProbabilityAnalysis analysis(*loaded.run->program, sink, options);
  const NetProbabilities& two = analysis.Analyze(*loaded.Model("TwoDice"));
  EXPECT_EQ(two.success, (std::vector<std::string>{"high"}));
  EXPECT_NEAR(two.success_probability, Outcome(two, "high"), 1e-12);
  const NetProbabilities& die = analysis.Analyze(*loaded.Model("Die"));
  EXPECT_EQ(die.success, (std::vector<std::string>{"one"}));
  EXPECT_NEAR(die.success_probability, 1.0 / 6, 1e-12);
  // Its success is not a failure path; the most likely failures end in the other faces.
  ASSERT_FALSE(die.failure_paths.empty());
  for (const FailurePath& path : die.failure_paths) EXPECT_NE(path.end, "one");
  const NetProbabilities& retry = analysis.Analyze(*loaded.Model("Retry"));
  EXPECT_EQ(retry.success, (std::vector<std::string>{"done"}));
  EXPECT_NEAR(retry.success_probability, 1, 1e-12);
  EXPECT_TRUE(retry.failure_paths.empty());
}

// A random block of `size` states whose edges stay within a window, so it falls into several
// strongly connected components and singletons. Absorbing state 0 is "pass" (to the next copy,
// when blocks are put in series), 1 is "fail".
struct RandomBlock {
  std::uint32_t size = 0;
  std::vector<AbsorbingChain::Edge> edges;  // `to` of absorbing edges: 0 pass, 1 fail
};

RandomBlock MakeRandomBlock(std::uint32_t size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.05, 1.0);
  RandomBlock block;
  block.size = size;
  for (std::uint32_t s = 0; s < size; ++s) {
    double w[4] = {unit(rng), unit(rng), unit(rng), unit(rng) * 1e-4};
    const double total = w[0] + w[1] + w[2] + w[3];
    // Forward by 1 to 8, back by 1 to 12 (cycles), the pass exit from the last states, and fail.
    const auto forward = std::min<std::uint32_t>(size - 1, s + 1 + rng() % 8);
    const std::uint32_t back = s >= 12 ? s - rng() % 12 : s;
    const bool last = s + 1 == size;
    block.edges.push_back({s, last ? 0u : forward, last, w[0] / total});
    block.edges.push_back({s, rng() % 3 == 0 ? s : back, false, w[1] / total});
    block.edges.push_back({s, s + 9 >= size ? 0u : forward, s + 9 >= size, w[2] / total});
    block.edges.push_back({s, 1, true, w[3] / total});
  }
  return block;
}

// Dense Gaussian elimination with partial pivoting: (I − Q)ᵀ v = e_0.
std::vector<double> DenseVisits(const RandomBlock& block) {
  const std::size_t n = block.size;
  std::vector<std::vector<double>> a(n, std::vector<double>(n + 1, 0.0));
  for (std::size_t i = 0; i < n; ++i) a[i][i] = 1;
  a[0][n] = 1;
  for (const auto& e : block.edges) {
    if (!e.to_absorbing) a[e.to][e.from] -= e.p;
  }
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r) {
      if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
    }
    std::swap(a[c], a[pivot]);
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = a[r][c] / a[c][c];
      if (f == 0) continue;
      for (std::size_t k = c; k <= n; ++k) a[r][k] -= f * a[c][k];
    }
  }
  std::vector<double> v(n);
  for (std::size_t c = n; c-- > 0;) {
    double x = a[c][n];
    for (std::size_t k = c + 1; k < n; ++k) x -= a[c][k] * v[k];
    v[c] = x / a[c][c];
  }
  return v;
}

TEST(Probability, ChainSolverAgreesWithDenseEliminationAcrossComponents) {
  const RandomBlock block = MakeRandomBlock(300, 7);
  const std::vector<double> dense = DenseVisits(block);
  double pass = 0;
  for (const auto& e : block.edges) {
    if (e.to_absorbing && e.to == 0) pass += dense[e.from] * e.p;
  }
  AbsorbingChain one;
  one.transient = block.size;
  one.absorbing = 2;
  one.edges = block.edges;
  const ChainSolution single = SolveChain(one);
  ASSERT_TRUE(single.solved) << single.error;
  for (std::uint32_t s = 0; s < block.size; ++s) EXPECT_NEAR(single.visits[s], dense[s], 1e-12) << s;
  EXPECT_NEAR(single.absorption[0], pass, 1e-12);
  EXPECT_NEAR(single.absorption[0] + single.absorption[1], 1, 1e-12);
  // The same chain with its edges in no particular order (the solver then sorts them itself).
  AbsorbingChain shuffled = one;
  std::shuffle(shuffled.edges.begin(), shuffled.edges.end(), std::mt19937(11));
  const ChainSolution unordered = SolveChain(shuffled);
  ASSERT_TRUE(unordered.solved) << unordered.error;
  for (std::uint32_t s = 0; s < block.size; ++s) EXPECT_NEAR(unordered.visits[s], dense[s], 1e-12) << s;

  // 400 copies in series (120,000 states, factorised on several threads where there are
  // cores): the visits of copy c are those of one copy times pass^c.
  constexpr std::uint32_t kCopies = 400;
  AbsorbingChain series;
  series.transient = block.size * kCopies;
  series.absorbing = 2;
  for (std::uint32_t c = 0; c < kCopies; ++c) {
    const std::uint32_t offset = c * block.size;
    for (const auto& e : block.edges) {
      if (e.to_absorbing && e.to == 0 && c + 1 < kCopies) {
        series.edges.push_back({e.from + offset, offset + block.size, false, e.p});
      } else if (e.to_absorbing) {
        series.edges.push_back({e.from + offset, e.to, true, e.p});
      } else {
        series.edges.push_back({e.from + offset, e.to + offset, false, e.p});
      }
    }
  }
  const ChainSolution solution = SolveChain(series);
  ASSERT_TRUE(solution.solved) << solution.error;
  double worst = 0;
  for (std::uint32_t c = 0; c < kCopies; ++c) {
    const double scale = std::pow(pass, c);
    for (std::uint32_t s = 0; s < block.size; ++s) {
      const double expected = dense[s] * scale;
      worst = std::max(worst, std::abs(solution.visits[c * block.size + s] - expected) / expected);
    }
  }
  EXPECT_GT(pass, 0.5);  // the copies far down the series still get visits to compare
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(solution.absorption[0], std::pow(pass, kCopies), 1e-9 * std::pow(pass, kCopies));
}

TEST(Probability, ChainSolverHandlesAMillionStates) {
  // A long chain with a retry at every state: every state is visited 1 / 0.9 times.
  AbsorbingChain chain;
  chain.transient = 1'000'000;
  chain.absorbing = 1;
  chain.cost.assign(chain.transient, 1.0);
  for (std::uint32_t s = 0; s < chain.transient; ++s) {
    const bool last = s + 1 == chain.transient;
    chain.edges.push_back({s, last ? 0u : s + 1, last, 0.9});
    chain.edges.push_back({s, s, false, 0.1});
  }
  const ChainSolution solution = SolveChain(chain);
  ASSERT_TRUE(solution.solved) << solution.error;
  EXPECT_NEAR(solution.absorption[0], 1, 1e-9);
  EXPECT_NEAR(solution.visits[0], 1 / 0.9, 1e-12);
  EXPECT_NEAR(solution.visits.back(), 1 / 0.9, 1e-9);
  EXPECT_NEAR(solution.expected_cost, 1e6 / 0.9, 1e-3);
}

}  // namespace
}  // namespace lr
