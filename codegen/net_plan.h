#pragma once
/// A net as the state-machine targets (C++, Java) emit it: a loop over the index of the running
/// node; each node a fresh instance of its model, bound by the transition that entered it, run,
/// and its outcome routed to the next node or to the net's outcome. The targets differ only in
/// spelling; what a net means is decided here once.

#include <functional>
#include <map>
#include <optional>
#include <set>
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

/// How a C-like target spells the loop of a net's run method; everything else (the `switch`
/// over `at`, the bindings by `via`, the routes) is common syntax of C++ and Java.
struct NetSpelling {
  std::string at_once_prologue;  // before `return OUTCOME;` of a net that finishes at once
  std::string after_locals;      // after `int at …; int via …;`
  std::string loop_head;         // the loop and the `outcome` variable, up to `switch (at)`
  std::function<std::string(const ModelSymbol& model)> declare_node;  // `T node;`
  std::function<std::string(const std::string& literal)> run_node;   // runs `node`, sets `outcome`
  std::function<std::string(const std::string& literal)> outcome_is;  // a condition
  std::function<std::string(const std::string& literal)> stop;        // throws with a message
  std::function<std::string(const std::string& net)> unhandled;       // the loop's last statement
  std::function<std::string(const std::string& qualified)> device;    // `Devices` member name
  std::function<std::string(const ast::Expr& expr)> value;            // an assigned expression
  std::function<std::string(const std::string& literal)> string;      // a string literal
  const std::set<std::string, std::less<>>* keywords = nullptr;       // for the nodes' members
};

/// The body of a net's run method (indented for a method of a class at namespace level).
/// `members` names the net's own parameters, for propagation.
std::string WriteNetBody(const Program& program, const ModelSymbol& net,
                         const std::map<std::string, std::string>& members, const NetSpelling& spelling);

}  // namespace lr
