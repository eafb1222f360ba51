#include "codegen/net_plan.h"

#include <map>
#include <set>

#include "codegen/names.h"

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

std::string WriteNetBody(const Program& program, const ModelSymbol& model,
                         const std::map<std::string, std::string>& members, const NetSpelling& spelling) {
  const NetPlan plan = PlanNet(program, model);
  if (plan.start_outcome) return spelling.at_once_prologue + "    return " + spelling.string(*plan.start_outcome) + ";\n";
  // `at` is the running node, `via` the transition that entered it (for its bindings).
  std::string out = "    int at = " + std::to_string(plan.start) + ";\n    int via = " +
                    std::to_string(plan.start_transition) + ";\n" + spelling.after_locals + spelling.loop_head +
                    "      switch (at) {\n";
  for (std::size_t n = 0; n < plan.nodes.size(); ++n) {
    const NetPlan::Node& node = plan.nodes[n];
    if (node.model == nullptr) continue;
    NameScope child_names(*spelling.keywords);
    std::map<const ParamInfo*, std::string> member;
    for (const ParamInfo& param : program.info(node.model).params) member[&param] = child_names.Get(param.decl->name.name);
    out += "        case " + std::to_string(n) + ": {\n          " + spelling.declare_node(*node.model) + "\n";
    for (const ParamInfo* device : node.devices) {
      out += "          node." + member[device] + " = devices." + spelling.device(device->type.interface->qualified_name) + ";\n";
    }
    if (!node.entries.empty()) {
      out += "          switch (via) {\n";
      for (const NetPlan::Entry& entry : node.entries) {
        out += "            case " + std::to_string(entry.transition) + ": ";
        for (const NetPlan::Binding& binding : entry.bindings) {
          out += "node." + member[binding.param] + " = " +
                 (binding.assigned != nullptr ? spelling.value(*binding.assigned)
                                              : members.at(binding.propagated->decl->name.name)) +
                 "; ";
        }
        out += "break;\n";
      }
      out += "            default: break;\n          }\n";
    }
    out += spelling.run_node(spelling.string(node.name)) + "          break;\n        }\n";
  }
  out += "        default: " + spelling.stop(spelling.string("no start in " + model.name)) + ";\n      }\n";
  out += "      switch (at) {\n";
  for (std::size_t n = 0; n < plan.nodes.size(); ++n) {
    if (plan.nodes[n].routes.empty()) continue;
    out += "        case " + std::to_string(n) + ":\n";
    for (const NetPlan::Route& route : plan.nodes[n].routes) {
      out += "          if (" + spelling.outcome_is(spelling.string(route.outcome)) + ") ";
      if (route.node >= 0) {
        out += "{ at = " + std::to_string(route.node) + "; via = " + std::to_string(route.transition) + "; continue; }\n";
      } else {
        out += "return " + spelling.string(route.net_outcome) + ";\n";
      }
    }
    out += "          break;\n";
  }
  out += "        default: break;\n      }\n";
  return out + "      " + spelling.unhandled(model.name) + "\n    }\n";
}

}  // namespace lr
