#pragma once
/// A scenario file (`--scenario FILE`, docs/simulation.md): the outcome to take at each
/// decision, one line per decision, in execution order:
///
///     # comment
///     first/pick/grasp   grasped
///     first/screwing/spin  notTightened
///
/// The path names action instances from the simulated model down (the model's own name may
/// lead it). Lines apply in order; an action the simulation decides may be listed too and must
/// then agree.

#include <optional>
#include <string>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/source.h"

namespace lr {

struct ScenarioLine {
  std::vector<std::string> path;  // instance names
  std::string outcome;
  Span span;          // the whole line
  Span outcome_span;  // the outcome word
};

struct Scenario {
  std::vector<ScenarioLine> lines;
  Span file;  // the first byte of the file, for findings about the file as a whole
};

/// Reads a scenario already added to `sources`. Malformed lines are LR614 findings.
Scenario ParseScenario(const SourceManager& sources, FileId file, DiagnosticSink& sink);

}  // namespace lr
