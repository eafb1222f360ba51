#pragma once
/// Outcome summaries and net analyses (docs/language.md, Reachability): computed bottom-up over
/// all models once (actions, then skills, tasks, processes — the layers make the order well
/// founded), each model summarised once and memoized. Reports LR401–LR407 and LR409, with
/// witnesses: the shortest `node:outcome` path from `start` that shows the finding.

#include <string>
#include <vector>

#include "analysis/program.h"
#include "frontend/diagnostic.h"

namespace lr {

/// The outcomes a model can finish with. `known` is false when the net could not be analysed
/// completely (no start, unresolved nodes); its declared outcomes then stand in, so that a broken
/// child never causes findings in its parents.
struct OutcomeSummary {
  std::vector<std::string> outcomes;
  bool known = true;
};

struct NetAnalysis {
  std::vector<OutcomeSummary> summaries;  // parallel to Program::infos()
};

auto AnalyzeNets(const Program& program, DiagnosticSink& sink) -> NetAnalysis;

/// A re-check's analyses: the nets whose `redo` entry (parallel to Program::infos()) is true
/// are analysed and report; the others keep their summaries of `previous`, which must be the
/// analysis of a program with the same declarations.
auto AnalyzeNets(const Program& program, DiagnosticSink& sink, const NetAnalysis& previous,
                 const std::vector<bool>& redo) -> NetAnalysis;

}  // namespace lr
