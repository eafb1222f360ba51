#pragma once
/// The probabilistic outcome analysis (docs/probability.md): every net becomes an absorbing
/// Markov chain whose transient states are its nodes and whose absorbing states are its outcomes;
/// a node that is a net contributes its own outcome distribution, composed bottom-up with each
/// model solved once (per instance only where outcome statistics or simulated durations differ
/// between instances). Solved exactly with a sparse LU (analysis/markov_chain.h).

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/markov_chain.h"
#include "analysis/outcome_stats.h"
#include "analysis/program.h"
#include "frontend/diagnostic.h"

namespace lr {

struct ProbabilityOptions {
  const OutcomeStats* stats = nullptr;
  /// Mean duration in s of action instances, by instance path from the simulated root
  /// (`ScrewAssembly/first/pick/open`), as the simulation measured it in a workcell. A net that
  /// a simulated net uses, analysed on its own, takes the durations of its instances in that
  /// net's runs (the mean over its instances), not those of its own run as a root.
  const std::map<std::string, double>* simulated_durations = nullptr;
  /// Which outcomes count as success: per model name, else `default_success`; a net that
  /// declares none of the listed outcomes (or with no list) succeeds with its first declared
  /// outcome.
  std::map<std::string, std::vector<std::string>> success_by_model;
  std::vector<std::string> default_success;
  std::size_t failure_paths = 3;  // how many of the most likely failure paths to list
};

struct FailurePath {
  std::vector<std::string> steps;  // `node:outcome` from the start
  std::string end;                 // the failure outcome, or "stuck"
  double probability = 0;
};

struct NetProbabilities {
  const ModelSymbol* model = nullptr;
  std::string path;  // the instance path it was solved for (the model name for a root)
  bool solved = false;
  std::string error;  // when not solved: why (no start transition, singular system)
  std::vector<std::pair<std::string, double>> outcomes;  // declared outcomes, in order
  double stuck = 0;     // probability of an outcome no transition takes (LR404)
  double livelock = 0;  // probability of never reaching an outcome (LR407)
  double expected_time = 0;  // s until the net finishes; +infinity with a livelock
  std::vector<std::pair<std::string, double>> executions;  // expected runs per action model
  std::vector<FailurePath> failure_paths;
  std::vector<std::string> success;  // the outcomes counted as success
  double success_probability = 0;
  /// Where action durations came from, counted over the action instances below this net.
  std::size_t durations_simulated = 0, durations_declared = 0, durations_zero = 0;
  std::vector<std::string> uniform_actions;  // actions without likelihoods: assumed uniform
  std::uint32_t system_size = 0;             // transient states of this net's chain
};

class ProbabilityAnalysis {
 public:
  /// Statistics naming unknown paths or outcomes are reported (LR504) into `sink`.
  ProbabilityAnalysis(const Program& program, DiagnosticSink& sink, ProbabilityOptions options);
  ~ProbabilityAnalysis();

  /// `model` (a skill, task or process) analysed as the root of its runs.
  const NetProbabilities& Analyze(const ModelSymbol& model);

  /// The chain the analysis solves for `model` as a root (for benchmarks and cross-checks).
  AbsorbingChain ChainOf(const ModelSymbol& model);

  /// The outcome distribution of one action instance (exits' `p`, statistics, or uniform).
  std::vector<std::pair<std::string, double>> ActionDistribution(const ModelSymbol& action,
                                                                 const std::string& path,
                                                                 bool* uniform = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// LR502 and LR503 for one analysed net.
struct Gate {
  std::optional<double> min_success_probability;
  std::optional<double> max_expected_time;  // s
};
void CheckGate(const NetProbabilities& result, const Gate& gate, DiagnosticSink& sink);

}  // namespace lr
