#include "analysis/probability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>
#include <set>

#include "analysis/markov_chain.h"

namespace lr {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A constant `duration` clause in seconds (literals and arithmetic), or nullopt.
std::optional<double> Constant(const ast::Expr* expr) {
  if (expr == nullptr) return std::nullopt;
  if (const auto* q = std::get_if<ast::QuantityLiteral>(&expr->node)) {
    if (q->unit == nullptr) return std::nullopt;
    return q->value_in_si;
  }
  if (const auto* i = std::get_if<ast::IntLiteral>(&expr->node)) return static_cast<double>(i->value);
  if (const auto* d = std::get_if<ast::DoubleLiteral>(&expr->node)) return d->value;
  if (const auto* u = std::get_if<ast::UnaryExpr>(&expr->node)) {
    const auto value = Constant(u->operand.get());
    if (!value || u->op != ast::UnaryOp::kNegate) return std::nullopt;
    return -*value;
  }
  if (const auto* b = std::get_if<ast::BinaryExpr>(&expr->node)) {
    const auto l = Constant(b->lhs.get());
    const auto r = Constant(b->rhs.get());
    if (!l || !r) return std::nullopt;
    switch (b->op) {
      case ast::BinaryOp::kAdd: return *l + *r;
      case ast::BinaryOp::kSubtract: return *l - *r;
      case ast::BinaryOp::kMultiply: return *l * *r;
      case ast::BinaryOp::kDivide: return *r == 0 ? std::nullopt : std::optional<double>(*l / *r);
      default: return std::nullopt;
    }
  }
  return std::nullopt;
}

std::string Percent(double p) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g%%", 100 * p);
  return buffer;
}

}  // namespace

struct ProbabilityAnalysis::Impl {
  const Program& program;
  DiagnosticSink& sink;
  ProbabilityOptions options;
  std::set<std::string> specific;  // instance paths with statistics or durations below them
  std::map<const ModelSymbol*, NetProbabilities> by_model;
  std::map<std::string, NetProbabilities> by_path;
  std::set<const ModelSymbol*> in_progress;
  std::set<std::string> reported;

  Impl(const Program& p, DiagnosticSink& s, ProbabilityOptions o)
      : program(p), sink(s), options(std::move(o)) {
    auto add_prefixes = [&](const std::string& path) {
      for (std::size_t slash = path.find('/'); slash != std::string::npos;
           slash = path.find('/', slash + 1)) {
        specific.insert(path.substr(0, slash));
      }
      specific.insert(path);
    };
    if (options.stats) {
      for (const auto& [path, counts] : options.stats->by_path) add_prefixes(path);
    }
    if (options.simulated_durations) {
      for (const auto& [path, seconds] : *options.simulated_durations) add_prefixes(path);
    }
  }

  std::vector<std::pair<std::string, double>> Distribution(const ModelSymbol& action,
                                                           const std::string& path, bool* uniform);
  const NetProbabilities& Solve(const ModelSymbol& model, const std::string& path);
  void FailurePaths(NetProbabilities& result, const ast::Net& net,
                    const std::vector<std::vector<std::pair<std::string, double>>>& dist,
                    const std::map<std::pair<std::size_t, std::string>, std::string>& labels_to,
                    int start);
};

std::vector<std::pair<std::string, double>> ProbabilityAnalysis::Impl::Distribution(
    const ModelSymbol& action, const std::string& path, bool* uniform) {
  const auto& ast_action = std::get<ast::Action>(action.file->model);
  std::vector<std::pair<std::string, double>> out;
  for (const ast::ExitRule& exit : ast_action.exits) out.push_back({exit.outcome.name, 0.0});
  if (uniform) *uniform = false;
  if (out.empty()) return out;
  // Statistics from execution logs, with Laplace's rule of succession: (count + 1) / (n + k).
  if (options.stats) {
    if (auto it = options.stats->by_path.find(path); it != options.stats->by_path.end()) {
      double total = 0;
      for (const OutcomeCount& c : it->second) {
        const bool known = std::any_of(out.begin(), out.end(),
                                       [&](const auto& o) { return o.first == c.outcome; });
        if (!known) {
          if (reported.insert(path + "\n" + c.outcome).second) {
            Diagnostic& d = sink.Report(Code::LR504, c.span,
                                        "`" + path + "` (action `" + action.name +
                                            "`) has no outcome `" + c.outcome + "`");
            d.notes.push_back({"its exits are declared here", ast_action.name.span});
          }
          continue;
        }
        total += static_cast<double>(c.count);
      }
      for (auto& [outcome, p] : out) {
        double count = 0;
        for (const OutcomeCount& c : it->second) {
          if (c.outcome == outcome) count += static_cast<double>(c.count);
        }
        p = (count + 1) / (total + static_cast<double>(out.size()));
      }
      return out;
    }
  }
  // The exits' `(p = …)`, normalised (LR501 reports when they are incomplete or off).
  double given = 0;
  std::size_t missing = 0;
  for (std::size_t e = 0; e < out.size(); ++e) {
    if (ast_action.exits[e].likelihood) {
      out[e].second = std::max(0.0, *ast_action.exits[e].likelihood);
      given += out[e].second;
    } else {
      ++missing;
    }
  }
  if (missing == out.size()) {
    for (auto& [outcome, p] : out) p = 1.0 / static_cast<double>(out.size());
    if (uniform) *uniform = out.size() > 1;
    return out;
  }
  if (missing > 0) {
    const double share = std::max(0.0, 1 - given) / static_cast<double>(missing);
    for (std::size_t e = 0; e < out.size(); ++e) {
      if (!ast_action.exits[e].likelihood) out[e].second = share;
    }
  }
  double sum = 0;
  for (const auto& [outcome, p] : out) sum += p;
  for (auto& [outcome, p] : out) p = sum > 0 ? p / sum : 1.0 / static_cast<double>(out.size());
  return out;
}

const NetProbabilities& ProbabilityAnalysis::Impl::Solve(const ModelSymbol& model,
                                                         const std::string& path) {
  const bool own = specific.contains(path);
  if (own) {
    if (auto it = by_path.find(path); it != by_path.end()) return it->second;
  } else if (auto it = by_model.find(&model); it != by_model.end()) {
    return it->second;
  }
  NetProbabilities result;
  result.model = &model;
  result.path = path;
  const auto* net = std::get_if<ast::Net>(&model.file->model);
  const ModelInfo& info = program.info(&model);
  for (const std::string& outcome : info.outcomes) result.outcomes.push_back({outcome, 0.0});
  auto finish = [&]() -> const NetProbabilities& {
    auto& store = own ? by_path[path] : by_model[&model];
    store = std::move(result);
    return store;
  };
  if (net == nullptr || !in_progress.insert(&model).second) {
    result.error = net == nullptr ? "not a net" : "the net contains itself";
    return finish();
  }
  const std::size_t n = net->nodes.size();
  std::map<std::string, std::size_t> node_of;
  for (std::size_t i = 0; i < n; ++i) node_of.try_emplace(net->nodes[i].name.name, i);
  std::map<std::string, std::size_t> outcome_of;
  for (std::size_t k = 0; k < info.outcomes.size(); ++k) outcome_of.try_emplace(info.outcomes[k], k);

  // Each node: its outcome distribution, time, and what it runs.
  std::vector<std::vector<std::pair<std::string, double>>> dist(n);
  std::vector<double> stuck(n, 0), livelock(n, 0), time(n, 0);
  std::vector<std::vector<std::pair<std::string, double>>> runs(n);
  std::set<std::string> uniform;
  for (std::size_t i = 0; i < n; ++i) {
    const ModelSymbol* child = i < info.node_models.size() ? info.node_models[i] : nullptr;
    const std::string child_path = path + "/" + net->nodes[i].name.name;
    if (child == nullptr) {
      stuck[i] = 1;  // unresolved (LR101): the run cannot go on
      continue;
    }
    if (child->kind == ast::ModelKind::kAction) {
      bool assumed = false;
      dist[i] = Distribution(*child, child_path, &assumed);
      if (assumed) uniform.insert(child->qualified_name);
      if (dist[i].empty()) stuck[i] = 1;
      runs[i] = {{child->qualified_name, 1.0}};
      const auto& action = std::get<ast::Action>(child->file->model);
      std::optional<double> seconds;
      if (options.simulated_durations) {
        if (auto it = options.simulated_durations->find(child_path);
            it != options.simulated_durations->end()) {
          seconds = it->second;
          ++result.durations_simulated;
        }
      }
      if (!seconds) {
        seconds = Constant(action.duration.get());
        ++(seconds ? result.durations_declared : result.durations_zero);
      }
      time[i] = seconds.value_or(0);
      continue;
    }
    const NetProbabilities& sub = Solve(*child, child_path);
    dist[i] = sub.outcomes;
    stuck[i] = sub.solved ? sub.stuck : 1;
    livelock[i] = sub.livelock;
    time[i] = sub.expected_time;
    runs[i] = sub.executions;
    uniform.insert(sub.uniform_actions.begin(), sub.uniform_actions.end());
    result.durations_simulated += sub.durations_simulated;
    result.durations_declared += sub.durations_declared;
    result.durations_zero += sub.durations_zero;
  }
  result.uniform_actions.assign(uniform.begin(), uniform.end());

  // Where each (node, outcome) leads: a node, an outcome of the net, or nowhere (stuck).
  constexpr std::size_t kOutcome = 1u << 31;
  std::map<std::pair<std::size_t, std::string>, std::size_t> next;
  std::map<std::pair<std::size_t, std::string>, std::string> labels_to;
  int start = -1;
  std::optional<std::size_t> start_outcome;
  for (const ast::Transition& t : net->transitions) {
    std::optional<std::size_t> target;
    if (auto it = node_of.find(t.target.name); it != node_of.end()) target = it->second;
    if (auto it = outcome_of.find(t.target.name); !target && it != outcome_of.end()) {
      target = kOutcome | it->second;
    }
    if (!target) continue;  // LR104
    if (t.from_start) {
      if (start < 0 && !start_outcome) {
        if (*target & kOutcome) {
          start_outcome = *target & ~kOutcome;
        } else {
          start = static_cast<int>(*target);
        }
      }
      continue;
    }
    for (const ast::TransitionSource& s : t.sources) {
      auto it = node_of.find(s.node.name);
      if (it == node_of.end()) continue;
      const std::size_t i = it->second;
      std::vector<std::string> outcomes;
      if (s.outcome) {
        outcomes.push_back(s.outcome->name);
      } else {
        for (const auto& [o, p] : dist[i]) outcomes.push_back(o);
      }
      for (const std::string& o : outcomes) {
        next.try_emplace({i, o}, *target);  // the first wins (LR405)
        labels_to.try_emplace({i, o}, t.target.name);
      }
    }
  }
  const std::vector<std::string>* success = nullptr;
  if (auto it = options.success_by_model.find(model.name); it != options.success_by_model.end()) {
    success = &it->second;
  } else if (!options.default_success.empty()) {
    success = &options.default_success;
  }
  if (success) {
    for (const std::string& s : *success) {
      if (outcome_of.contains(s)) result.success.push_back(s);
    }
  } else if (!info.outcomes.empty()) {
    result.success.push_back(info.outcomes.front());
  }
  if (start_outcome) {
    result.solved = true;
    result.outcomes[*start_outcome].second = 1;
  } else if (start < 0) {
    result.error = "no start transition";
  } else {
    AbsorbingChain chain;
    chain.transient = static_cast<std::uint32_t>(n);
    const auto outcomes = static_cast<std::uint32_t>(info.outcomes.size());
    chain.absorbing = outcomes + 2;  // the outcomes, stuck, and a child's livelock
    chain.start = static_cast<std::uint32_t>(start);
    for (std::size_t i = 0; i < n; ++i) {
      const auto from = static_cast<std::uint32_t>(i);
      for (const auto& [o, p] : dist[i]) {
        if (p <= 0) continue;
        auto it = next.find({i, o});
        if (it == next.end()) {
          chain.edges.push_back({from, outcomes, true, p});
        } else if (it->second & kOutcome) {
          chain.edges.push_back({from, static_cast<std::uint32_t>(it->second & ~kOutcome), true, p});
        } else {
          chain.edges.push_back({from, static_cast<std::uint32_t>(it->second), false, p});
        }
      }
      if (stuck[i] > 0) chain.edges.push_back({from, outcomes, true, stuck[i]});
      if (livelock[i] > 0) chain.edges.push_back({from, outcomes + 1, true, livelock[i]});
    }
    const ChainSolution solution = SolveChain(chain);
    result.system_size = solution.system_size;
    if (!solution.solved) {
      result.error = solution.error;
    } else {
      result.solved = true;
      for (std::uint32_t k = 0; k < outcomes; ++k) result.outcomes[k].second = solution.absorption[k];
      result.stuck = solution.absorption[outcomes];
      result.livelock = solution.livelock + solution.absorption[outcomes + 1];
      double expected = 0;
      std::map<std::string, double> executions;
      for (std::size_t i = 0; i < n; ++i) {
        const double v = solution.visits[i];
        if (v <= 0) continue;
        expected += v * time[i];
        for (const auto& [action, count] : runs[i]) executions[action] += v * count;
      }
      result.expected_time = result.livelock > 1e-12 ? kInfinity : expected;
      result.executions.assign(executions.begin(), executions.end());
    }
  }
  for (const auto& [outcome, p] : result.outcomes) {
    if (std::find(result.success.begin(), result.success.end(), outcome) != result.success.end()) {
      result.success_probability += p;
    }
  }
  if (result.solved && start >= 0) FailurePaths(result, *net, dist, labels_to, start);
  in_progress.erase(&model);
  return finish();
}

void ProbabilityAnalysis::Impl::FailurePaths(
    NetProbabilities& result, const ast::Net& net,
    const std::vector<std::vector<std::pair<std::string, double>>>& dist,
    const std::map<std::pair<std::size_t, std::string>, std::string>& labels_to, int start) {
  // Best-first over partial paths: they leave the queue in order of decreasing probability, so
  // the first failure ends found are the most likely failure paths.
  struct Record {
    int node;
    int parent;
    std::string step;
    double p;
  };
  std::vector<Record> records{{start, -1, {}, 1.0}};
  auto cmp = [&](int a, int b) { return records[a].p < records[b].p; };
  std::priority_queue<int, std::vector<int>, decltype(cmp)> queue(cmp);
  queue.push(0);
  std::map<std::string, std::size_t> node_of;
  for (std::size_t i = 0; i < net.nodes.size(); ++i) node_of.try_emplace(net.nodes[i].name.name, i);
  constexpr std::size_t kMaxRecords = 100'000;
  while (!queue.empty() && result.failure_paths.size() < options.failure_paths &&
         records.size() < kMaxRecords) {
    const int r = queue.top();
    queue.pop();
    const Record record = records[r];
    if (record.node < 0) {
      FailurePath path;
      path.probability = record.p;
      path.end = record.step.substr(record.step.rfind(' ') + 1);
      for (int k = record.parent; k > 0; k = records[k].parent) path.steps.push_back(records[k].step);
      std::reverse(path.steps.begin(), path.steps.end());
      path.steps.push_back(record.step.substr(0, record.step.rfind(' ')));
      result.failure_paths.push_back(std::move(path));
      continue;
    }
    const auto i = static_cast<std::size_t>(record.node);
    for (const auto& [o, p] : dist[i]) {
      if (p <= 0) continue;
      const std::string step = net.nodes[i].name.name + ":" + o;
      auto to = labels_to.find({i, o});
      if (to == labels_to.end()) {
        records.push_back({-1, r, step + " stuck", record.p * p});
        queue.push(static_cast<int>(records.size() - 1));
        continue;
      }
      if (auto node = node_of.find(to->second); node != node_of.end()) {
        records.push_back({static_cast<int>(node->second), r, step, record.p * p});
        queue.push(static_cast<int>(records.size() - 1));
      } else if (std::find(result.success.begin(), result.success.end(), to->second) ==
                 result.success.end()) {
        records.push_back({-1, r, step + " " + to->second, record.p * p});
        queue.push(static_cast<int>(records.size() - 1));
      }
    }
  }
}

ProbabilityAnalysis::ProbabilityAnalysis(const Program& program, DiagnosticSink& sink,
                                         ProbabilityOptions options)
    : impl_(std::make_unique<Impl>(program, sink, std::move(options))) {}

ProbabilityAnalysis::~ProbabilityAnalysis() = default;

const NetProbabilities& ProbabilityAnalysis::Analyze(const ModelSymbol& model) {
  return impl_->Solve(model, model.name);
}

std::vector<std::pair<std::string, double>> ProbabilityAnalysis::ActionDistribution(
    const ModelSymbol& action, const std::string& path, bool* uniform) {
  return impl_->Distribution(action, path, uniform);
}

void CheckGate(const NetProbabilities& result, const Gate& gate, DiagnosticSink& sink) {
  if (!result.solved || result.model == nullptr) return;
  const Span at = result.model->file->model_name()->span;
  std::string success;
  for (const std::string& s : result.success) success += (success.empty() ? "`" : ", `") + s + "`";
  if (gate.min_success_probability && result.success_probability < *gate.min_success_probability) {
    Diagnostic& d = sink.Report(
        Code::LR502, at,
        "`" + result.model->name + "` ends in " + (success.empty() ? "success" : success) +
            " with probability " + Percent(result.success_probability) +
            ", below the configured minimum " + Percent(*gate.min_success_probability));
    for (const FailurePath& path : result.failure_paths) {
      std::string steps;
      for (const std::string& step : path.steps) steps += (steps.empty() ? "" : " -> ") + step;
      d.notes.push_back({"most likely failure (" + Percent(path.probability) + "): " + steps +
                             " -> " + path.end,
                         Span{}});
    }
    d.help = "make the failing steps more reliable, add a recovery for them, or lower "
             "`min_success_probability` in lightrocks.toml if the process may fail that often";
  }
  if (gate.max_expected_time && result.expected_time > *gate.max_expected_time) {
    char buffer[160];
    if (std::isinf(result.expected_time)) {
      std::snprintf(buffer, sizeof buffer, "the expected cycle time of `%s` is unbounded (a livelock "
                    "with probability %s); the budget is %.3g s",
                    result.model->name.c_str(), Percent(result.livelock).c_str(),
                    *gate.max_expected_time);
    } else {
      std::snprintf(buffer, sizeof buffer,
                    "the expected cycle time of `%s` is %.5g s, above the budget of %.5g s",
                    result.model->name.c_str(), result.expected_time, *gate.max_expected_time);
    }
    Diagnostic& d = sink.Report(Code::LR503, at, buffer);
    d.help = "the longest expected contributions are the actions run most often; see "
             "`lightrocks analyze` for the expected runs of each action";
  }
}

}  // namespace lr
