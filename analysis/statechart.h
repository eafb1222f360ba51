#pragma once
/// The statechart IR (docs/language.md, Running a net; the paper's toolchain): a process, task
/// or skill becomes a hierarchical statechart. Each net is a composite state holding one state
/// per node — composite for nets, simple for actions — and one final state per outcome of the
/// net; transitions are labelled with the outcome of their source and carry the parameter
/// bindings of their target.
/// Built once per model; simulation and code generation share it.

#include <string>
#include <vector>

#include "analysis/program.h"

namespace lr {

/// How a parameter of a node gets its value on one transition (docs/language.md, Parameters on
/// transitions).
struct StatechartBinding {
  enum class Source { kAssigned, kPropagated, kDefault, kRuntime };
  std::string parameter;
  Source source;
  const ast::Expr* value = nullptr;  // kAssigned: the expression; kDefault: the default
  std::string text;                  // the value as written, or the propagated parameter
};

struct StatechartState {
  enum class Kind { kComposite, kSimple, kFinal };
  Kind kind;
  std::string name;                    // node instance name, or outcome name for a final state
  const ModelSymbol* model = nullptr;  // composite and simple states
  int parent = -1;
  std::vector<int> children;
  int initial = -1;  // composite: the child the start transition enters
  std::vector<StatechartBinding> initial_bindings;  // composite: bindings of the start transition
  Span span;
};

struct StatechartTransition {
  int source;           // a child state of the composite it lives in
  std::string outcome;  // the source's outcome that fires it
  int target;
  std::vector<StatechartBinding> bindings;  // one per parameter of the target's model, in order
  Span span;
};

struct Statechart {
  std::vector<StatechartState> states;  // states[0] is the root
  std::vector<StatechartTransition> transitions;
};

/// @pre `model` is a skill, task or process of `program` without unresolved nodes.
Statechart BuildStatechart(const Program& program, const ModelSymbol& model);

}  // namespace lr
