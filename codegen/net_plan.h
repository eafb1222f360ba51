#pragma once
/// A net as the state-machine targets (C++, Java) emit it: a loop over the index of the running
/// node; each node a fresh instance of its model, bound by the transition that entered it, run,
/// and its outcome routed to the next node or to the net's outcome. The targets differ only in
/// spelling; what a net means is decided here once.

#include <optional>
#include <string>
#include <vector>

#include "analysis/program.h"

namespace lr {

struct NetPlan {
  /// A parameter of a node's model set when a transition enters the node: to the transition's
  /// assignment, else to the net's parameter of the same name (propagation). Parameters with
  /// neither keep their defaults; robot API parameters are bound from the devices instead.
  struct Binding {
    const ParamInfo* param = nullptr;
    const ast::Expr* assigned = nullptr;
    const ParamInfo* propagated = nullptr;  // the net's parameter
  };
  /// A transition into a node, with the bindings it makes (only transitions that make some).
  struct Entry {
    std::size_t transition = 0;
    std::vector<Binding> bindings;
  };
  /// Where one outcome of a node leads; the first transition for an outcome wins (LR405).
  struct Route {
    std::string outcome;
    int node = -1;            // the next node, or -1 for the net's outcome
    std::string net_outcome;  // when `node` is -1
    std::size_t transition = 0;
  };
  struct Node {
    std::string name;
    const ModelSymbol* model = nullptr;       // nullptr when unresolved: the node is not run
    std::vector<const ParamInfo*> devices;    // the model's robot API parameters
    std::vector<Entry> entries;
    std::vector<Route> routes;
  };
  std::optional<std::string> start_outcome;  // `start -> outcome`: the net finishes at once
  int start = -1;                            // the first node (-1: no start transition)
  int start_transition = -1;
  std::vector<Node> nodes;                   // in declaration order
};

NetPlan PlanNet(const Program& program, const ModelSymbol& net);

}  // namespace lr
