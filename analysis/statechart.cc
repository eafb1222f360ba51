#include "analysis/statechart.h"

#include <unordered_map>

#include "frontend/printer.h"

namespace lr {
namespace {

std::vector<StatechartBinding> Bindings(const ModelInfo& net_info,
                                        const ModelInfo& target, const ast::Transition& t) {
  std::vector<StatechartBinding> bindings;
  for (const ParamInfo& param : target.params) {
    const std::string& name = param.decl->name.name;
    StatechartBinding binding{name, StatechartBinding::Source::kRuntime, nullptr, {}};
    const ast::Assignment* assigned = nullptr;
    for (const ast::Assignment& a : t.assignments) {
      if (a.parameter.name == name) assigned = &a;
    }
    if (param.type.is_robot_api()) {
      binding.text = "bound by the workcell";
    } else if (assigned != nullptr) {
      binding.source = StatechartBinding::Source::kAssigned;
      binding.value = assigned->value.get();
      binding.text = PrintExpr(*assigned->value);
    } else if (net_info.FindParam(name) != nullptr) {
      binding.source = StatechartBinding::Source::kPropagated;
      binding.text = name;
    } else if (param.decl->default_value) {
      binding.source = StatechartBinding::Source::kDefault;
      binding.value = param.decl->default_value.get();
      binding.text = PrintExpr(*param.decl->default_value);
    }
    bindings.push_back(std::move(binding));
  }
  return bindings;
}

class Builder {
 public:
  explicit Builder(const Program& program) : program_(program) {}

  int Expand(const ModelSymbol& model, const std::string& name, int parent, Span span) {
    const int self = static_cast<int>(chart_.states.size());
    const bool is_net = model.kind != ast::ModelKind::kAction;
    chart_.states.push_back(StatechartState{
        is_net ? StatechartState::Kind::kComposite : StatechartState::Kind::kSimple, name,
        &model, parent, {}, -1, {}, span});
    if (parent >= 0) chart_.states[parent].children.push_back(self);
    if (!is_net) return self;
    const ast::Net& net = std::get<ast::Net>(model.file->model);
    const ModelInfo& info = program_.info(&model);
    std::unordered_map<std::string_view, int> state_of;
    for (std::size_t n = 0; n < net.nodes.size(); ++n) {
      const ModelSymbol* node_model = info.node_models[n];
      if (node_model == nullptr) continue;
      state_of.try_emplace(net.nodes[n].name.name,
                           Expand(*node_model, net.nodes[n].name.name, self, net.nodes[n].span));
    }
    for (const ast::Identifier& outcome : net.outcomes) {
      const int final_state = static_cast<int>(chart_.states.size());
      chart_.states.push_back(StatechartState{StatechartState::Kind::kFinal, outcome.name,
                                              nullptr, self, {}, -1, {}, outcome.span});
      chart_.states[self].children.push_back(final_state);
      state_of.try_emplace(outcome.name, final_state);
    }
    for (const ast::Transition& t : net.transitions) {
      auto target = state_of.find(t.target.name);
      if (target == state_of.end()) continue;
      const StatechartState& target_state = chart_.states[target->second];
      const ModelInfo* target_info =
          target_state.model != nullptr ? &program_.info(target_state.model) : nullptr;
      std::vector<StatechartBinding> bindings =
          target_info ? Bindings(info, *target_info, t) : std::vector<StatechartBinding>{};
      if (t.from_start) {
        chart_.states[self].initial = target->second;
        chart_.states[self].initial_bindings = std::move(bindings);
        continue;
      }
      for (const ast::TransitionSource& s : t.sources) {
        auto source = state_of.find(s.node.name);
        if (source == state_of.end() || chart_.states[source->second].model == nullptr) continue;
        const auto& outcomes = program_.info(chart_.states[source->second].model).outcomes;
        if (s.outcome) {
          chart_.transitions.push_back({source->second, s.outcome->name, target->second, bindings, s.span});
        } else {
          for (const std::string& outcome : outcomes) {
            chart_.transitions.push_back({source->second, outcome, target->second, bindings, s.span});
          }
        }
      }
    }
    return self;
  }

  Statechart Take() { return std::move(chart_); }

 private:
  const Program& program_;
  Statechart chart_;
};

}  // namespace

Statechart BuildStatechart(const Program& program, const ModelSymbol& model) {
  Builder builder(program);
  builder.Expand(model, model.name, -1, model.file->model_name()->span);
  return builder.Take();
}

}  // namespace lr
