#include "analysis/probability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <queue>
#include <set>
#include <unordered_map>

#include "analysis/constant.h"
#include "analysis/markov_chain.h"

namespace lr {
namespace {

using OutcomeList = std::vector<std::pair<std::string, double>>;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string Percent(double p) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g%%", 100 * p);
  return buffer;
}

bool IsNet(const ModelSymbol& model) {
  return model.kind == ast::ModelKind::kSkill || model.kind == ast::ModelKind::kTask ||
         model.kind == ast::ModelKind::kProcess;
}

// The instance paths of `measured` as the analysis reads them. A net that another measured net
// uses is measured in that net's runs, where its parameters (the taught poses above all) are
// bound; its own run as a root has them unbound, and its motions measure nothing. So a net
// that a measured net uses takes the durations of its instances there, the mean over its
// instances at each relative path, and the root itself keeps its own: every net's expected
// time then comes from the same runs as the top-level one's.
std::map<std::string, double> DurationsByRoot(const Program& program,
                                              const std::map<std::string, double>& measured) {
  // Measured paths begin with the root's simple name; an ambiguous name is left as it is.
  std::map<std::string, const ModelSymbol*> net_named;
  for (const ModelSymbol& model : program.symbols().models()) {
    if (!IsNet(model)) continue;
    auto [it, added] = net_named.emplace(model.name, &model);
    if (!added) it->second = nullptr;
  }
  auto root_of = [&](const std::string& path) -> const ModelSymbol* {
    const auto it = net_named.find(path.substr(0, path.find('/')));
    return it == net_named.end() ? nullptr : it->second;
  };
  // Calls `visit(net, rest)` for every net instance on `path` below its root, `rest` being the
  // path below that instance.
  auto walk = [&](const std::string& path, auto&& visit) {
    const ModelSymbol* model = root_of(path);
    std::size_t at = path.find('/');
    while (model != nullptr && at != std::string::npos) {
      const std::size_t next = path.find('/', at + 1);
      if (next == std::string::npos) return;  // the action itself
      const std::string name = path.substr(at + 1, next - at - 1);
      const auto* net = std::get_if<ast::Net>(&model->file->model);
      const ModelSymbol* child = nullptr;
      if (net != nullptr) {
        const auto& node_models = program.info(model).node_models;
        for (std::size_t n = 0; n < net->nodes.size() && n < node_models.size(); ++n) {
          if (net->nodes[n].name.name == name) child = node_models[n];
        }
      }
      if (child == nullptr || !IsNet(*child)) return;
      visit(*child, path.substr(next + 1));
      model = child;
      at = next;
    }
  };
  std::set<const ModelSymbol*> used;  // nets that a measured net runs
  for (const auto& [path, seconds] : measured) {
    walk(path, [&](const ModelSymbol& net, const std::string&) { used.insert(&net); });
  }
  std::map<const ModelSymbol*, std::map<std::string, std::pair<double, std::size_t>>> in_context;
  std::map<std::string, double> out;
  for (const auto& [path, seconds] : measured) {
    const ModelSymbol* root = root_of(path);
    if (root != nullptr && used.contains(root)) continue;  // measured again in its users' runs
    out.emplace(path, seconds);
    const double measured_seconds = seconds;  // a structured binding is not captured (clang 14)
    walk(path, [&](const ModelSymbol& net, const std::string& rest) {
      auto& sum = in_context[&net][rest];
      sum.first += measured_seconds;
      ++sum.second;
    });
  }
  for (const auto& [net, by_rest] : in_context) {
    for (const auto& [rest, sum] : by_rest) {
      out[net->name + "/" + rest] = sum.first / static_cast<double>(sum.second);
    }
  }
  return out;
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
  AbsorbingChain* capture = nullptr;  // ChainOf: where the root's chain goes
  std::string capture_path;
  // The simulated durations by instance path from each analysed root (DurationsByRoot).
  std::map<std::string, double> durations;

  Impl(const Program& p, DiagnosticSink& s, ProbabilityOptions o)
      : program(p), sink(s), options(std::move(o)) {
    if (options.simulated_durations) {
      durations = DurationsByRoot(program, *options.simulated_durations);
    }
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
    for (const auto& [path, seconds] : durations) add_prefixes(path);
  }

  std::vector<std::pair<std::string, double>> Distribution(const ModelSymbol& action,
                                                           const std::string& path, bool* uniform);
  const NetProbabilities& Solve(const ModelSymbol& model, const std::string& path);
  void FailurePaths(NetProbabilities& result, const ast::Net& net, const ModelInfo& info,
                    const std::vector<const OutcomeList*>& dist,
                    const std::vector<std::vector<std::int64_t>>& target_of, int start);
  // Distributions of action models without statistics, computed once per model.
  std::unordered_map<const ModelSymbol*, std::pair<std::vector<std::pair<std::string, double>>, bool>>
      declared;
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
  std::unordered_map<std::string_view, std::size_t> node_of;
  node_of.reserve(n);
  for (std::size_t i = 0; i < n; ++i) node_of.try_emplace(net->nodes[i].name.name, i);
  std::map<std::string, std::size_t> outcome_of;
  for (std::size_t k = 0; k < info.outcomes.size(); ++k) outcome_of.try_emplace(info.outcomes[k], k);

  // Each node: its outcome distribution, time, and what it runs.
  static const OutcomeList kNone;
  std::vector<const OutcomeList*> dist(n, &kNone);
  std::deque<OutcomeList> owned;  // distributions from statistics, per instance
  std::vector<double> stuck(n, 0), livelock(n, 0), time(n, 0);
  std::vector<std::vector<std::pair<std::string, double>>> runs(n);
  std::vector<const ModelSymbol*> action_of(n, nullptr);  // action nodes run their model once
  std::set<std::string> uniform;
  // Instance paths matter only when statistics or simulated durations name some.
  const bool by_instance = !specific.empty();
  for (std::size_t i = 0; i < n; ++i) {
    const ModelSymbol* child = i < info.node_models.size() ? info.node_models[i] : nullptr;
    const std::string child_path = by_instance ? path + "/" + net->nodes[i].name.name : std::string();
    if (child == nullptr) {
      stuck[i] = 1;  // unresolved (LR101): the run cannot go on
      continue;
    }
    if (child->kind == ast::ModelKind::kAction) {
      bool assumed = false;
      if (by_instance && options.stats && options.stats->by_path.contains(child_path)) {
        owned.push_back(Distribution(*child, child_path, &assumed));
        dist[i] = &owned.back();
      } else {
        auto cached = declared.find(child);
        if (cached == declared.end()) {
          bool flat = false;
          auto d = Distribution(*child, {}, &flat);
          cached = declared.emplace(child, std::make_pair(std::move(d), flat)).first;
        }
        dist[i] = &cached->second.first;
        assumed = cached->second.second;
      }
      if (assumed) uniform.insert(child->qualified_name);
      if (dist[i]->empty()) stuck[i] = 1;
      action_of[i] = child;
      const auto& action = std::get<ast::Action>(child->file->model);
      std::optional<double> seconds;
      if (by_instance) {
        if (auto it = durations.find(child_path); it != durations.end()) {
          seconds = it->second;
          ++result.durations_simulated;
        }
      }
      if (!seconds) {
        seconds = ConstantValue(action.duration.get());
        ++(seconds ? result.durations_declared : result.durations_zero);
      }
      time[i] = seconds.value_or(0);
      continue;
    }
    const NetProbabilities& sub = Solve(*child, child_path);
    dist[i] = &sub.outcomes;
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

  // Where each (node, outcome) leads: a node, an outcome of the net (kOutcome | k), or
  // nowhere (-1, stuck); parallel to `dist`.
  constexpr std::int64_t kOutcome = std::int64_t{1} << 40;
  std::vector<std::vector<std::int64_t>> target_of(n);
  for (std::size_t i = 0; i < n; ++i) target_of[i].assign(dist[i]->size(), -1);
  int start = -1;
  std::optional<std::size_t> start_outcome;
  for (const ast::Transition& t : net->transitions) {
    std::int64_t target = -1;
    if (auto it = node_of.find(t.target.name); it != node_of.end()) {
      target = static_cast<std::int64_t>(it->second);
    } else if (auto o = outcome_of.find(t.target.name); o != outcome_of.end()) {
      target = kOutcome | static_cast<std::int64_t>(o->second);
    }
    if (target < 0) continue;  // LR104
    if (t.from_start) {
      if (start < 0 && !start_outcome) {
        if (target & kOutcome) {
          start_outcome = static_cast<std::size_t>(target & ~kOutcome);
        } else {
          start = static_cast<int>(target);
        }
      }
      continue;
    }
    for (const ast::TransitionSource& s : t.sources) {
      auto it = node_of.find(s.node.name);
      if (it == node_of.end()) continue;
      const std::size_t i = it->second;
      for (std::size_t k = 0; k < dist[i]->size(); ++k) {
        if (s.outcome && (*dist[i])[k].first != s.outcome->name) continue;
        if (target_of[i][k] == -1) target_of[i][k] = target;  // the first wins (LR405)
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
  }
  // A net none of whose outcomes is listed (a sub-net under a global `success_outcomes` that
  // names the process's outcomes) succeeds with its first declared outcome, as without a list.
  if (result.success.empty() && !info.outcomes.empty()) {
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
    std::size_t edges = 0;
    for (std::size_t i = 0; i < n; ++i) edges += dist[i]->size() + 2;
    chain.edges.reserve(edges);
    for (std::size_t i = 0; i < n; ++i) {
      const auto from = static_cast<std::uint32_t>(i);
      for (std::size_t k = 0; k < dist[i]->size(); ++k) {
        const double p = (*dist[i])[k].second;
        if (p <= 0) continue;
        const std::int64_t to = target_of[i][k];
        if (to < 0) {
          chain.edges.push_back({from, outcomes, true, p});
        } else if (to & kOutcome) {
          chain.edges.push_back({from, static_cast<std::uint32_t>(to & ~kOutcome), true, p});
        } else {
          chain.edges.push_back({from, static_cast<std::uint32_t>(to), false, p});
        }
      }
      if (stuck[i] > 0) chain.edges.push_back({from, outcomes, true, stuck[i]});
      if (livelock[i] > 0) chain.edges.push_back({from, outcomes + 1, true, livelock[i]});
    }
    const ChainSolution solution = SolveChain(chain);
    if (capture != nullptr && path == capture_path) *capture = chain;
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
      std::unordered_map<const ModelSymbol*, double> direct;
      for (std::size_t i = 0; i < n; ++i) {
        const double v = solution.visits[i];
        if (v <= 0) continue;
        expected += v * time[i];
        if (action_of[i] != nullptr) direct[action_of[i]] += v;
        for (const auto& [action, count] : runs[i]) executions[action] += v * count;
      }
      for (const auto& [action, count] : direct) executions[action->qualified_name] += count;
      result.expected_time = result.livelock > 1e-12 ? kInfinity : expected;
      result.executions.assign(executions.begin(), executions.end());
    }
  }
  for (const auto& [outcome, p] : result.outcomes) {
    if (std::find(result.success.begin(), result.success.end(), outcome) != result.success.end()) {
      result.success_probability += p;
    }
  }
  if (result.solved && start >= 0) FailurePaths(result, *net, info, dist, target_of, start);
  in_progress.erase(&model);
  return finish();
}

void ProbabilityAnalysis::Impl::FailurePaths(
    NetProbabilities& result, const ast::Net& net, const ModelInfo& info,
    const std::vector<const OutcomeList*>& dist,
    const std::vector<std::vector<std::int64_t>>& target_of, int start) {
  constexpr std::int64_t kOutcome = std::int64_t{1} << 40;
  // Best-first over partial paths: they leave the queue in order of decreasing probability, so
  // the first failure ends found are the most likely failure paths.
  // A record is one step: from node `from` with its outcome `k`, to `node` (or an end).
  struct Record {
    int node;    // the node reached, -1 at an end
    int parent;  // the record before, -1 at the start
    int from;    // the node whose outcome was taken
    int k;       // that outcome's index
    std::int64_t end;  // at an end: -1 stuck, else the outcome index
    double p;
  };
  std::vector<Record> records{{start, -1, -1, -1, 0, 1.0}};
  auto cmp = [&](int a, int b) { return records[a].p < records[b].p; };
  std::priority_queue<int, std::vector<int>, decltype(cmp)> queue(cmp);
  queue.push(0);
  auto label = [&](const Record& r) {
    return net.nodes[static_cast<std::size_t>(r.from)].name.name + ":" +
           (*dist[static_cast<std::size_t>(r.from)])[static_cast<std::size_t>(r.k)].first;
  };
  constexpr std::size_t kMaxRecords = 20'000;
  while (!queue.empty() && result.failure_paths.size() < options.failure_paths &&
         records.size() < kMaxRecords) {
    const int r = queue.top();
    queue.pop();
    const Record record = records[r];
    if (record.node < 0) {
      FailurePath path;
      path.probability = record.p;
      path.end = record.end < 0 ? "stuck" : info.outcomes[static_cast<std::size_t>(record.end)];
      for (int k = r; k > 0; k = records[k].parent) path.steps.push_back(label(records[k]));
      std::reverse(path.steps.begin(), path.steps.end());
      result.failure_paths.push_back(std::move(path));
      continue;
    }
    const auto i = static_cast<std::size_t>(record.node);
    for (std::size_t k = 0; k < dist[i]->size(); ++k) {
      const double p = (*dist[i])[k].second;
      if (p <= 0) continue;
      const std::int64_t to = target_of[i][k];
      Record next{-1, r, record.node, static_cast<int>(k), -1, record.p * p};
      if (to >= 0 && !(to & kOutcome)) {
        next.node = static_cast<int>(to);
      } else if (to >= 0) {
        next.end = to & ~kOutcome;
        const std::string& outcome = info.outcomes[static_cast<std::size_t>(next.end)];
        if (std::find(result.success.begin(), result.success.end(), outcome) != result.success.end()) {
          continue;  // a success: not a failure path
        }
      }
      records.push_back(next);
      queue.push(static_cast<int>(records.size() - 1));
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

AbsorbingChain ProbabilityAnalysis::ChainOf(const ModelSymbol& model) {
  AbsorbingChain chain;
  impl_->by_model.erase(&model);
  impl_->by_path.erase(model.name);
  impl_->capture = &chain;
  impl_->capture_path = model.name;
  impl_->Solve(model, model.name);
  impl_->capture = nullptr;
  return chain;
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
