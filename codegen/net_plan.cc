#include "codegen/net_plan.h"

#include <map>
#include <set>

namespace lr {

NetPlan PlanNet(const Program& program, const ModelSymbol& model) {
  NetPlan plan;
  const ModelInfo& info = program.info(&model);
  const auto& net = std::get<ast::Net>(model.file->model);
  std::map<std::string, std::size_t> node_of;
  for (std::size_t n = 0; n < net.nodes.size(); ++n) node_of.try_emplace(net.nodes[n].name.name, n);
  for (std::size_t t = 0; t < net.transitions.size(); ++t) {
    const ast::Transition& transition = net.transitions[t];
    if (!transition.from_start || plan.start_transition >= 0) continue;
    plan.start_transition = static_cast<int>(t);
    if (auto it = node_of.find(transition.target.name); it != node_of.end()) {
      plan.start = static_cast<int>(it->second);
    } else {
      plan.start_outcome = transition.target.name;
    }
  }
  auto net_param = [&](const std::string& name) -> const ParamInfo* {
    for (const ParamInfo& param : info.params) {
      if (param.decl->name.name == name) return &param;
    }
    return nullptr;
  };
  for (std::size_t n = 0; n < net.nodes.size(); ++n) {
    NetPlan::Node node;
    node.name = net.nodes[n].name.name;
    node.model = n < info.node_models.size() ? info.node_models[n] : nullptr;
    if (node.model != nullptr) {
      const ModelInfo& child = program.info(node.model);
      for (const ParamInfo& param : child.params) {
        if (param.type.is_robot_api()) node.devices.push_back(&param);
      }
      for (std::size_t t = 0; t < net.transitions.size(); ++t) {
        const ast::Transition& transition = net.transitions[t];
        if (transition.target.name != node.name) continue;
        NetPlan::Entry entry{t, {}};
        for (const ParamInfo& param : child.params) {
          if (param.type.is_robot_api()) continue;
          NetPlan::Binding binding{&param, nullptr, nullptr};
          for (const ast::Assignment& a : transition.assignments) {
            if (a.parameter.name == param.decl->name.name) binding.assigned = a.value.get();
          }
          if (binding.assigned == nullptr) binding.propagated = net_param(param.decl->name.name);
          if (binding.assigned != nullptr || binding.propagated != nullptr) entry.bindings.push_back(binding);
        }
        if (!entry.bindings.empty()) node.entries.push_back(std::move(entry));
      }
    }
    std::set<std::string> routed;
    for (std::size_t t = 0; t < net.transitions.size(); ++t) {
      const ast::Transition& transition = net.transitions[t];
      if (transition.from_start) continue;
      for (const ast::TransitionSource& source : transition.sources) {
        if (source.node.name != node.name) continue;
        // `node -> x` without an outcome takes every outcome of the node's model.
        std::vector<std::string> outcomes;
        if (source.outcome) {
          outcomes.push_back(source.outcome->name);
        } else if (node.model != nullptr) {
          outcomes = program.info(node.model).outcomes;
        }
        for (const std::string& outcome : outcomes) {
          if (!routed.insert(outcome).second) continue;  // the first wins (LR405)
          NetPlan::Route route{outcome, -1, {}, t};
          if (auto it = node_of.find(transition.target.name); it != node_of.end()) {
            route.node = static_cast<int>(it->second);
          } else {
            route.net_outcome = transition.target.name;
          }
          node.routes.push_back(std::move(route));
        }
      }
    }
    plan.nodes.push_back(std::move(node));
  }
  return plan;
}

}  // namespace lr
