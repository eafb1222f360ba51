// `diff`: what the change does to the models it reaches. Reachability is computed here from the
// resolved programs by the rules of docs/language.md (Reachability) for the reached models and
// what they use only, not for the whole library; probabilities come from the probabilistic
// analysis (analysis/probability.h), generated code from the C++ target.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

#include "analysis/probability.h"
#include "codegen/generator.h"
#include "pipeline/analyze.h"
#include "pipeline/internal/diff_session.h"

namespace lr::internal {

std::vector<const ModelSymbol*> UsedModels(const Program& program, const ModelSymbol& model) {
  std::vector<const ModelSymbol*> used;
  const ModelInfo& info = program.info(&model);
  for (const ModelSymbol* node : info.node_models) {
    if (node != nullptr) used.push_back(node);
  }
  auto diagram = [&](const InterfaceSymbol* interface) {
    if (interface != nullptr && interface->diagram != nullptr) used.push_back(interface->diagram);
  };
  for (const ParamInfo& param : info.params) {
    if (param.type.kind == Type::Kind::kInterface) diagram(param.type.interface);
  }
  for (const CallSite& call : info.execution_calls) diagram(call.interface);
  for (const CallSite& call : info.rule_calls) diagram(call.interface);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  return used;
}

UsersMap UsersOf(const Program& program) {
  UsersMap users;
  for (const ModelSymbol& model : program.symbols().models()) {
    for (const ModelSymbol* used : UsedModels(program, model)) {
      if (used != &model) users[used].push_back(&model);
    }
  }
  return users;
}

std::set<const ModelSymbol*> UsersClosure(const UsersMap& users,
                                          const std::set<const ModelSymbol*>& seeds) {
  std::set<const ModelSymbol*> reached(seeds.begin(), seeds.end());
  std::vector<const ModelSymbol*> pending(seeds.begin(), seeds.end());
  while (!pending.empty()) {
    const ModelSymbol* model = pending.back();
    pending.pop_back();
    auto it = users.find(model);
    if (it == users.end()) continue;
    for (const ModelSymbol* user : it->second) {
      if (reached.insert(user).second) pending.push_back(user);
    }
  }
  return reached;
}

namespace {

// What a model can finish with and, for a net, which of its nodes `start` reaches over live
// transitions. `known` is false where the net cannot be analysed completely (no start, an
// unresolved node): its declared outcomes stand in, as in analysis/net_analysis.h.
struct Reach {
  std::vector<std::string> outcomes;
  std::vector<bool> node_reachable;  // parallel to ast::Net::nodes
  bool known = true;
};

class Reachability {
 public:
  explicit Reachability(const Program& program) : program_(program) {}
  const Reach& Of(const ModelSymbol* model);

 private:
  Reach OfNet(const ModelSymbol& model, const ast::Net& net);
  // The outcomes a node's model can finish with (its declared ones where unknown).
  const std::vector<std::string>& Possible(const ModelSymbol* model) {
    const Reach& reach = Of(model);
    return reach.known ? reach.outcomes : program_.info(model).outcomes;
  }

  const Program& program_;
  std::map<const ModelSymbol*, Reach> memo_;
  std::set<const ModelSymbol*> active_;
};

const Reach& Reachability::Of(const ModelSymbol* model) {
  if (auto it = memo_.find(model); it != memo_.end()) return it->second;
  Reach reach;
  const auto* net = std::get_if<ast::Net>(&model->file->model);
  if (net == nullptr || !IsNet(model->kind)) {
    reach.outcomes = program_.info(model).outcomes;  // an action's exits
  } else if (!active_.insert(model).second) {
    // A net among its own nodes (a layer error): not analysable.
    reach.outcomes = program_.info(model).outcomes;
    reach.known = false;
    return memo_.emplace(model, std::move(reach)).first->second;
  } else {
    reach = OfNet(*model, *net);
    active_.erase(model);
  }
  return memo_.emplace(model, std::move(reach)).first->second;
}

Reach Reachability::OfNet(const ModelSymbol& model, const ast::Net& net) {
  const ModelInfo& info = program_.info(&model);
  Reach reach;
  reach.node_reachable.assign(net.nodes.size(), false);
  std::unordered_map<std::string_view, std::size_t> node_index;
  for (std::size_t i = 0; i < net.nodes.size(); ++i)
    node_index.try_emplace(net.nodes[i].name.name, i);
  for (const ModelSymbol* node : info.node_models) {
    if (node == nullptr) reach.known = false;
  }
  // Where each node's outcome leads: a node index, or ~outcome index.
  constexpr long kNoEdge = std::numeric_limits<long>::min();
  auto target_of = [&](const ast::Transition& t) -> long {
    if (auto it = node_index.find(t.target.name); it != node_index.end())
      return static_cast<long>(it->second);
    const auto& outcomes = info.outcomes;
    for (std::size_t o = 0; o < outcomes.size(); ++o) {
      if (outcomes[o] == t.target.name) return ~static_cast<long>(o);
    }
    return kNoEdge;
  };
  std::vector<std::map<std::string, long>> edges(net.nodes.size());
  std::vector<std::pair<std::size_t, long>> omitted;  // LR408: stands for every unhandled outcome
  std::vector<long> starts;
  for (const ast::Transition& t : net.transitions) {
    const long target = target_of(t);
    if (t.from_start) {
      starts.push_back(target);
      continue;
    }
    for (const ast::TransitionSource& source : t.sources) {
      auto it = node_index.find(source.node.name);
      if (it == node_index.end() || info.node_models[it->second] == nullptr) continue;
      const std::vector<std::string>& declared =
          program_.info(info.node_models[it->second]).outcomes;
      if (source.outcome) {
        edges[it->second].try_emplace(source.outcome->name, target);
      } else if (declared.size() == 1) {
        edges[it->second].try_emplace(declared[0], target);
      } else {
        omitted.emplace_back(it->second, target);
      }
    }
  }
  for (const auto& [node, target] : omitted) {
    for (const std::string& outcome : program_.info(info.node_models[node]).outcomes) {
      edges[node].try_emplace(outcome, target);
    }
  }
  if (starts.empty()) reach.known = false;
  std::vector<bool> outcome_reached(info.outcomes.size(), false);
  std::vector<std::size_t> pending;
  auto visit = [&](long target) {
    if (target == kNoEdge) return;
    if (target < 0) {
      outcome_reached[static_cast<std::size_t>(~target)] = true;
    } else if (!reach.node_reachable[static_cast<std::size_t>(target)]) {
      reach.node_reachable[static_cast<std::size_t>(target)] = true;
      pending.push_back(static_cast<std::size_t>(target));
    }
  };
  for (const long target : starts) visit(target);
  while (!pending.empty()) {
    const std::size_t node = pending.back();
    pending.pop_back();
    const ModelSymbol* node_model = info.node_models[node];
    if (node_model == nullptr) continue;
    for (const std::string& outcome : Possible(node_model)) {
      if (auto it = edges[node].find(outcome); it != edges[node].end()) visit(it->second);
    }
  }
  if (!reach.known) {
    reach.outcomes = info.outcomes;
    return reach;
  }
  for (std::size_t o = 0; o < info.outcomes.size(); ++o) {
    if (outcome_reached[o]) reach.outcomes.push_back(info.outcomes[o]);
  }
  return reach;
}

void CompareReachability(DiffSession& session) {
  Reachability before(session.base.program());
  Reachability after(session.head.program());
  for (const ModelSymbol* model : session.reached_head) {
    auto base_model = session.base_of.find(model);
    if (base_model == session.base_of.end()) continue;
    if (model->kind != ast::ModelKind::kAction && !IsNet(model->kind)) continue;
    const Reach& b = before.Of(base_model->second);
    const Reach& a = after.Of(model);
    if (!a.known || !b.known) continue;
    auto add = [&](ReachabilityChange::Subject subject, const std::string& name, bool reachable) {
      session.result.reachability.push_back(
          {subject, model->kind, model->qualified_name, name, reachable});
    };
    const std::set<std::string> was(b.outcomes.begin(), b.outcomes.end());
    const std::set<std::string> is(a.outcomes.begin(), a.outcomes.end());
    for (const std::string& outcome : a.outcomes) {
      if (!was.contains(outcome)) add(ReachabilityChange::Subject::kOutcome, outcome, true);
    }
    for (const std::string& outcome : b.outcomes) {
      if (!is.contains(outcome)) add(ReachabilityChange::Subject::kOutcome, outcome, false);
    }
    const auto* net_before = std::get_if<ast::Net>(&base_model->second->file->model);
    const auto* net_after = std::get_if<ast::Net>(&model->file->model);
    if (net_before == nullptr || net_after == nullptr) continue;
    std::map<std::string, bool> was_reachable;
    for (std::size_t i = 0; i < net_before->nodes.size(); ++i) {
      was_reachable.emplace(net_before->nodes[i].name.name, b.node_reachable[i]);
    }
    for (std::size_t i = 0; i < net_after->nodes.size(); ++i) {
      auto it = was_reachable.find(net_after->nodes[i].name.name);
      if (it != was_reachable.end() && it->second != a.node_reachable[i]) {
        add(ReachabilityChange::Subject::kNode, it->first, a.node_reachable[i]);
      }
    }
  }
  std::sort(session.result.reachability.begin(), session.result.reachability.end(),
            [](const ReachabilityChange& x, const ReachabilityChange& y) {
              return std::tie(x.model, x.subject, x.name) < std::tie(y.model, y.subject, y.name);
            });
}

// As `analyze` sets them: the configured success outcomes, and with a workcell the simulated
// action durations (`analyze --workcell`); without one an action takes its declared duration.
ProbabilityOptions ProbabilityOptionsOf(
    const Config& config, const std::optional<std::map<std::string, double>>& durations) {
  ProbabilityOptions options = ProbabilityOptionsFor(
      AnalysisGoals{config.thresholds, config.process_thresholds, /*failure_paths=*/0});
  if (durations) options.simulated_durations = &*durations;
  return options;
}

// The numbers compared, copied out of an analysis.
struct NetNumbers {
  bool solved = false;
  double success = 0;
  double time = 0;
  std::vector<std::pair<std::string, double>> outcomes;
};

NetNumbers NumbersOf(ProbabilityAnalysis& analysis, const ModelSymbol& model) {
  const NetProbabilities& r = analysis.Analyze(model);
  NetNumbers numbers;
  numbers.solved = r.solved;
  numbers.success = r.success_probability;
  numbers.time = r.expected_time;
  numbers.outcomes = r.outcomes;
  return numbers;
}

bool Differs(double before, double after) {
  if (std::isinf(before) || std::isinf(after)) return before != after;
  return std::abs(after - before) > 1e-9 * std::max(1.0, std::abs(before));
}

void CompareProbabilities(DiffSession& session) {
  DiagnosticSink scratch_base, scratch_head;  // LR504 belongs to `analyze`
  ProbabilityAnalysis before(session.base.program(), scratch_base,
                             ProbabilityOptionsOf(session.base.config, session.durations_base));
  ProbabilityAnalysis after(session.head.program(), scratch_head,
                            ProbabilityOptionsOf(session.head.config, session.durations_head));
  // Gates apply to the nets no other model uses (the processes of a library) and to every net
  // with its own `[diff.NAME]` table.
  const UsersMap& users = session.head.users;
  const Config& config = session.head.config;
  for (const ModelSymbol* model : session.reached_head) {
    auto base_model = session.base_of.find(model);
    if (!IsNet(model->kind) || base_model == session.base_of.end()) continue;
    const NetNumbers b = NumbersOf(before, *base_model->second);
    const NetNumbers a = NumbersOf(after, *model);
    if (!a.solved || !b.solved) continue;
    auto own = config.net_diff.find(model->name);
    const bool gated = !users.contains(model) || own != config.net_diff.end();
    DiffThresholds gate = config.diff;
    if (own != config.net_diff.end()) {
      if (own->second.max_success_probability_drop)
        gate.max_success_probability_drop = own->second.max_success_probability_drop;
      if (own->second.max_cycle_time_growth)
        gate.max_cycle_time_growth = own->second.max_cycle_time_growth;
      if (own->second.max_cycle_time_increase)
        gate.max_cycle_time_increase = own->second.max_cycle_time_increase;
    }
    auto add = [&](ProbabilityChange::Quantity quantity, const std::string& outcome, double was,
                   double is) {
      ProbabilityChange change;
      change.quantity = quantity;
      change.model_kind = model->kind;
      change.model = model->qualified_name;
      change.outcome = outcome;
      change.before = was;
      change.after = is;
      using Gate = ProbabilityChange::Gate;
      if (gated && quantity == ProbabilityChange::Quantity::kSuccessProbability &&
          gate.max_success_probability_drop && was - is > *gate.max_success_probability_drop) {
        change.crossed = Gate::kSuccessDrop;
        change.limit = *gate.max_success_probability_drop;
      }
      if (gated && quantity == ProbabilityChange::Quantity::kExpectedTime && is > was) {
        const bool grows_without_bound = std::isinf(is);
        if (gate.max_cycle_time_growth &&
            (grows_without_bound || (was > 0 && (is - was) / was > *gate.max_cycle_time_growth) ||
             (was == 0 && is > 0))) {
          change.crossed = Gate::kTimeGrowth;
          change.limit = *gate.max_cycle_time_growth;
        } else if (gate.max_cycle_time_increase &&
                   (grows_without_bound || is - was > *gate.max_cycle_time_increase)) {
          change.crossed = Gate::kTimeIncrease;
          change.limit = *gate.max_cycle_time_increase;
        }
      }
      session.result.probabilities.push_back(std::move(change));
    };
    if (Differs(b.success, a.success)) {
      add(ProbabilityChange::Quantity::kSuccessProbability, "", b.success, a.success);
    }
    std::map<std::string, std::pair<double, double>> outcomes;
    for (const auto& [outcome, p] : b.outcomes) outcomes[outcome].first = p;
    for (const auto& [outcome, p] : a.outcomes) outcomes[outcome].second = p;
    for (const auto& [outcome, p] : outcomes) {
      if (Differs(p.first, p.second)) {
        add(ProbabilityChange::Quantity::kOutcomeProbability, outcome, p.first, p.second);
      }
    }
    if (Differs(b.time, a.time))
      add(ProbabilityChange::Quantity::kExpectedTime, "", b.time, a.time);
  }
  std::sort(session.result.probabilities.begin(), session.result.probabilities.end(),
            [](const ProbabilityChange& x, const ProbabilityChange& y) {
              return std::tie(x.model, x.quantity, x.outcome) <
                     std::tie(y.model, y.quantity, y.outcome);
            });
}

int Layer(const ModelSymbol* model) {
  switch (model->kind) {
    case ast::ModelKind::kAction:
      return 1;
    case ast::ModelKind::kSkill:
      return 2;
    case ast::ModelKind::kTask:
      return 3;
    case ast::ModelKind::kProcess:
      return 4;
    default:
      return 9;
  }
}

// The generated C++ of each of `models` (and what they use), cut into one block per model. The C++
// target writes the robot API interfaces, the `Devices` struct, then one `struct` per action and
// net in layer order and by qualified name, each ending with `}  // namespace`, then `RunModel`.
// Empty when the text is not laid out so (a changed target): then nothing is compared.
std::map<const ModelSymbol*, std::string> GeneratedBlocks(
    const Program& program, const std::vector<const ModelSymbol*>& models) {
  std::map<const ModelSymbol*, std::string> blocks;
  const Generator* cpp = FindGenerator("cpp");
  if (cpp == nullptr || models.empty()) return blocks;
  std::vector<GeneratedFile> files = cpp->Generate(program, models);
  const GeneratedFile* header = nullptr;
  for (const GeneratedFile& file : files) {
    if (file.path == "lightrocks_models.h") header = &file;
  }
  if (header == nullptr) return blocks;
  std::vector<const ModelSymbol*> order = ModelsUsedBy(program, models);
  std::erase_if(order, [](const ModelSymbol* m) { return Layer(m) == 9; });
  std::sort(order.begin(), order.end(), [](const ModelSymbol* a, const ModelSymbol* b) {
    return std::make_pair(Layer(a), a->qualified_name) <
           std::make_pair(Layer(b), b->qualified_name);
  });
  const std::string& text = header->text;
  const std::string devices_end = "}  // namespace lightrocks_models\n\n";
  std::size_t at = text.find("struct Devices {");
  at = at == std::string::npos ? at : text.find(devices_end, at);
  if (at == std::string::npos) return blocks;
  at += devices_end.size();
  const std::string block_end = "\n}  // namespace\n\n";
  for (const ModelSymbol* model : order) {
    const std::size_t end = text.find(block_end, at);
    if (end == std::string::npos || text.compare(at, 10, "namespace ") != 0) return {};
    blocks[model] = text.substr(at, end + block_end.size() - at);
    at = end + block_end.size();
  }
  if (text.compare(at, 29, "namespace lightrocks_models {") != 0) return {};
  return blocks;
}

void CompareGeneratedCode(DiffSession& session) {
  // Only resolved models are generated: no error in their files or below them but those of the
  // net analyses (LR401–LR409: an unhandled outcome, a livelock), which the generators write as
  // the run-time stop they are. `lightrocks generate` itself refuses any error.
  auto error_files = [](const DiffSide& side) {
    std::set<FileId> files;
    for (const Diagnostic& d : side.run->diagnostics) {
      const std::string_view code = Info(d.code).name;
      if (d.severity == Severity::kError && d.span.valid() && !code.starts_with("LR40")) {
        files.insert(d.span.file);
      }
    }
    return files;
  };
  const std::set<FileId> base_errors = error_files(session.base);
  const std::set<FileId> head_errors = error_files(session.head);
  auto clean = [](const DiffSide& side, const std::set<FileId>& errors, const ModelSymbol* model) {
    for (const ModelSymbol* used : ModelsUsedBy(side.program(), {model})) {
      if (errors.contains(side.run->models.files[used->file_index].id)) return false;
      for (const ModelSymbol* node : side.program().info(used).node_models) {
        if (node == nullptr) return false;
      }
    }
    return true;
  };
  std::vector<const ModelSymbol*> heads, bases;
  for (const ModelSymbol* model : session.reached_head) {
    auto base_model = session.base_of.find(model);
    if (base_model == session.base_of.end() ||
        (model->kind != ast::ModelKind::kAction && !IsNet(model->kind))) {
      continue;
    }
    if (!clean(session.head, head_errors, model) ||
        !clean(session.base, base_errors, base_model->second)) {
      continue;
    }
    heads.push_back(model);
    bases.push_back(base_model->second);
  }
  const auto after = GeneratedBlocks(session.head.program(), heads);
  const auto before = GeneratedBlocks(session.base.program(), bases);
  if (after.empty() || before.empty()) return;
  auto lines = [](const std::string& text) {
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  };
  for (std::size_t i = 0; i < heads.size(); ++i) {
    auto a = after.find(heads[i]);
    auto b = before.find(bases[i]);
    if (a == after.end() || b == before.end() || a->second == b->second) continue;
    session.result.generated_code.push_back(
        {heads[i]->kind, heads[i]->qualified_name, lines(b->second), lines(a->second)});
  }
  std::sort(
      session.result.generated_code.begin(), session.result.generated_code.end(),
      [](const GeneratedCodeChange& x, const GeneratedCodeChange& y) { return x.model < y.model; });
}

}  // namespace

void CompareSemantics(DiffSession& session) {
  CompareReachability(session);
  CompareProbabilities(session);
  CompareGeneratedCode(session);
}

}  // namespace lr::internal
