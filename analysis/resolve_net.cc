// Skills, tasks and processes: nodes and their layers (LR201–LR203), transitions (LR104,
// LR408), assignments (LR206, LR304, LR307, types) and parameter propagation (LR303, LR309),
// unused parameters (LR308).
#include <set>

#include "analysis/internal/closest_name.h"
#include "analysis/internal/resolve_context.h"

namespace lr::internal {
namespace {

const ast::Net& NetOf(const ModelSymbol& model) { return std::get<ast::Net>(model.file->model); }

std::string Where(const ModelSymbol& model) {
  return std::string(Spelling(model.kind)) + " `" + model.name + "`";
}

// The kind a node of this net must have, and the code that says it does not.
struct LayerRule {
  ast::ModelKind node_kind;
  Code code;
};

LayerRule RuleFor(ast::ModelKind net_kind) {
  switch (net_kind) {
    case ast::ModelKind::kProcess: return {ast::ModelKind::kTask, Code::LR201};
    case ast::ModelKind::kTask: return {ast::ModelKind::kSkill, Code::LR202};
    default: return {ast::ModelKind::kAction, Code::LR203};
  }
}

std::string JoinQuoted(const std::vector<std::string>& names) {
  std::string result;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) result += i + 1 == names.size() ? " and " : ", ";
    result += "`" + names[i] + "`";
  }
  return result;
}

// A value to write in a `help:` for a parameter of this type.
std::string ExampleValue(const Type& type) {
  switch (type.kind) {
    case Type::Kind::kBoolean: return "true";
    case Type::Kind::kInt: return "0";
    case Type::Kind::kDouble: return "0.0";
    case Type::Kind::kString: return "\"\"";
    case Type::Kind::kPose: return "@somePose";
    case Type::Kind::kQuantity:
      for (const Unit& unit : AllUnits()) {
        if (unit.dimension == type.dimension) return "1 " + std::string(unit.spelling);
      }
      return "0";
    default: return "…";
  }
}

}  // namespace

void ResolveNetInterface(ResolveContext& context, const ModelSymbol& model) {
  FileScope& scope = *context.scopes[model.file_index];
  const ast::Net& net = NetOf(model);
  ModelInfo& info = context.program.info(&model);
  info.params = context.ResolveParameters(net.parameters, scope, false, Where(model));
  for (std::size_t i = 0; i < net.outcomes.size(); ++i) {
    const ast::Identifier& outcome = net.outcomes[i];
    if (info.HasOutcome(outcome.name)) {
      Diagnostic& d = context.sink.Report(Code::LR102, outcome.span,
                                          "outcome `" + outcome.name + "` is declared twice in " +
                                              Where(model));
      for (std::size_t k = 0; k < i; ++k) {
        if (net.outcomes[k].name == outcome.name) {
          d.notes.push_back({"first declared here", net.outcomes[k].span});
          break;
        }
      }
      continue;
    }
    info.outcomes.push_back(outcome.name);
  }
}

void CheckNetBody(ResolveContext& context, const ModelSymbol& model) {
  FileScope& scope = *context.scopes[model.file_index];
  const ast::Net& net = NetOf(model);
  ModelInfo& info = context.program.info(&model);
  const LayerRule rule = RuleFor(model.kind);
  std::set<std::string> used;

  // Nodes.
  info.node_models.assign(net.nodes.size(), nullptr);
  std::map<std::string, std::size_t> node_index;
  for (std::size_t n = 0; n < net.nodes.size(); ++n) {
    const ast::NetNode& node = net.nodes[n];
    const ModelSymbol* node_model = scope.ResolveModel(node.model, "model");
    if (node_model != nullptr && node_model->kind != rule.node_kind) {
      const std::string expected(Spelling(rule.node_kind));
      Diagnostic& d = context.sink.Report(
          rule.code, node.model.span,
          "node `" + node.name.name + "` of " + Where(model) + " is " +
              (node_model->kind == ast::ModelKind::kAction ? "an " : "a ") +
              std::string(Spelling(node_model->kind)) + " (`" + node_model->qualified_name +
              "`); the nodes of a " + std::string(Spelling(model.kind)) + " are " + expected +
              "s");
      if (node_model == &model) {
        d.notes.push_back({"a " + std::string(Spelling(model.kind)) + " cannot contain itself",
                           Span{}});
      }
      d.notes.push_back({"`" + node_model->name + "` is declared here",
                         node_model->file->model_name()->span});
      node_model = nullptr;
    }
    if (auto [it, inserted] = node_index.try_emplace(node.name.name, n); !inserted) {
      Diagnostic& d = context.sink.Report(Code::LR102, node.name.span,
                                          "node `" + node.name.name + "` is declared twice in " +
                                              Where(model));
      d.notes.push_back({"first declared here", net.nodes[it->second].name.span});
      continue;
    }
    if (info.HasOutcome(node.name.name)) {
      Diagnostic& d = context.sink.Report(Code::LR102, node.name.span,
                                          "`" + node.name.name + "` names both a node and an "
                                          "outcome of " + Where(model));
      d.notes.push_back({"the outcome is declared here", net.outcomes_span});
      d.help = "rename the node; a transition target must say which one it means";
    }
    info.node_models[n] = node_model;
  }
  auto find_node = [&](std::string_view name) -> const ast::NetNode* {
    auto it = node_index.find(std::string(name));
    return it == node_index.end() ? nullptr : &net.nodes[it->second];
  };
  auto model_of = [&](const ast::NetNode* node) {
    return info.node_models[static_cast<std::size_t>(node - net.nodes.data())];
  };

  std::vector<std::string> node_names;
  for (const ast::NetNode& node : net.nodes) node_names.push_back(node.name.name);

  ExprEnv env;
  env.params = info.params;
  env.where = Where(model);
  env.used_params = &used;
  std::vector<CallSite> calls;
  env.calls = &calls;

  for (const ast::Transition& transition : net.transitions) {
    // Sources.
    for (const ast::TransitionSource& source : transition.sources) {
      const ast::NetNode* node = find_node(source.node.name);
      if (node == nullptr) {
        Diagnostic& d = context.sink.Report(Code::LR104, source.node.span,
                                            "transition from unknown node `" + source.node.name +
                                                "` in " + Where(model));
        if (std::string help = DidYouMean(source.node.name, node_names); !help.empty()) {
          d.help = help;
        }
        if (info.HasOutcome(source.node.name)) {
          d.notes.push_back({"`" + source.node.name +
                                 "` is an outcome of the net; transitions lead to outcomes but "
                                 "never leave them",
                             Span{}});
        }
        continue;
      }
      const ModelSymbol* node_model = model_of(node);
      if (node_model == nullptr) continue;
      const ModelInfo& node_info = context.program.info(node_model);
      if (source.outcome) {
        if (!node_info.HasOutcome(source.outcome->name)) {
          Diagnostic& d = context.ReportAbout(
              *node_model, Code::LR104, source.outcome->span,
              "`" + source.node.name + "` (" + std::string(Spelling(node_model->kind)) + " `" +
                  node_model->name + "`) has no outcome `" + source.outcome->name + "`");
          if (!node_info.outcomes.empty()) {
            d.notes.push_back({"its outcomes are " + JoinQuoted(node_info.outcomes),
                               node_model->file->model_name()->span});
          }
          if (std::string help = DidYouMean(source.outcome->name, node_info.outcomes);
              !help.empty()) {
            d.help = help;
          }
        }
      } else if (node_info.outcomes.size() > 1) {
        Diagnostic& d = context.ReportAbout(
            *node_model, Code::LR408, source.span,
            "transition from `" + source.node.name + "` names no outcome, but " +
                std::string(Spelling(node_model->kind)) + " `" + node_model->name + "` has " +
                std::to_string(node_info.outcomes.size()) + ": " +
                JoinQuoted(node_info.outcomes));
        d.help = "write `" + source.node.name + ":" + node_info.outcomes[0] + "` (one transition "
                 "per outcome)";
      }
    }
    // Target.
    const ast::NetNode* target = find_node(transition.target.name);
    const bool target_is_outcome = target == nullptr && info.HasOutcome(transition.target.name);
    if (target == nullptr && !target_is_outcome) {
      Diagnostic& d = context.sink.Report(Code::LR104, transition.target.span,
                                          "transition to `" + transition.target.name +
                                              "`, which is neither a node nor an outcome of " +
                                              Where(model));
      if (!info.outcomes.empty()) {
        d.notes.push_back({"the outcomes are " + JoinQuoted(info.outcomes), net.outcomes_span});
      }
      std::vector<std::string> targets = node_names;
      targets.insert(targets.end(), info.outcomes.begin(), info.outcomes.end());
      if (std::string help = DidYouMean(transition.target.name, targets); !help.empty()) {
        d.help = help;
      }
    } else if (transition.from_start && target_is_outcome) {
      context.sink.Report(Code::LR104, transition.target.span,
                          "the start transition leads to the outcome `" + transition.target.name +
                              "`; it must lead to a node");
    }
    const ModelSymbol* target_model = target ? model_of(target) : nullptr;
    const ModelInfo* target_info = target_model ? &context.program.info(target_model) : nullptr;

    // Assignments.
    std::map<std::string, const ast::Assignment*> assigned;
    for (const ast::Assignment& assignment : transition.assignments) {
      const std::size_t first_call = calls.size();
      const Type value = context.checker.Check(*assignment.value, env);
      for (std::size_t c = first_call; c < calls.size(); ++c) {
        Diagnostic& d = context.sink.Report(
            Code::LR206, calls[c].span,
            "assignment calls `" + calls[c].method->name.name + "` in " + Where(model) +
                "; method calls are for actions alone");
        d.help = "call the method in an action's execution or rules and pass the result as an "
                 "outcome";
      }
      if (auto [it, inserted] = assigned.try_emplace(assignment.parameter.name, &assignment);
          !inserted) {
        Diagnostic& d = context.sink.Report(Code::LR307, assignment.parameter.span,
                                            "parameter `" + assignment.parameter.name +
                                                "` is assigned twice on this transition");
        d.notes.push_back({"first assigned here", it->second->parameter.span});
        continue;
      }
      if (target_is_outcome) {
        context.sink.Report(Code::LR304, assignment.parameter.span,
                            "assignment to `" + assignment.parameter.name +
                                "` on a transition to the outcome `" + transition.target.name +
                                "`; outcomes have no parameters");
        continue;
      }
      if (target_info == nullptr) continue;
      const ParamInfo* param = target_info->FindParam(assignment.parameter.name);
      if (param == nullptr) {
        Diagnostic& d = context.ReportAbout(
            *target_model, Code::LR304, assignment.parameter.span,
            "`" + transition.target.name + "` (" + std::string(Spelling(target_model->kind)) +
                " `" + target_model->name + "`) has no parameter `" + assignment.parameter.name +
                "`");
        std::vector<std::string> names;
        for (const ParamInfo& p : target_info->params) names.push_back(p.decl->name.name);
        if (!names.empty()) {
          d.notes.push_back({"its parameters are " + JoinQuoted(names),
                             target_model->file->model_name()->span});
        }
        if (std::string help = DidYouMean(assignment.parameter.name, names); !help.empty()) {
          d.help = help;
        }
        continue;
      }
      if (param->type.is_robot_api()) {
        context.sink.Report(Code::LR204, assignment.span,
                            "assignment to the robot API parameter `" + param->decl->name.name +
                                "`; the workcell binds robot API parameters, nets never assign "
                                "them");
        continue;
      }
      context.checker.CheckAssignable(param->type, value, *assignment.value, Code::LR301,
                                      "parameter `" + param->decl->name.name + "`");
    }

    // Propagation (docs/language.md, Parameters on transitions): assignment, else the net's
    // parameter of the same name, else the default, else LR303.
    if (target_info == nullptr) continue;
    for (const ParamInfo& param : target_info->params) {
      const std::string& name = param.decl->name.name;
      if (param.type.is_robot_api() || assigned.contains(name)) continue;
      if (const ParamInfo* outer = info.FindParam(name)) {
        used.insert(name);
        const bool compatible = outer->type.is_error() || param.type.is_error() ||
                                outer->type == param.type ||
                                (param.type.kind == Type::Kind::kDouble &&
                                 outer->type.kind == Type::Kind::kInt) ||
                                (param.type.kind == Type::Kind::kInterface &&
                                 outer->type.kind == Type::Kind::kInterface &&
                                 context.program.Extends(outer->type.interface,
                                                         param.type.interface));
        if (!compatible) {
          Diagnostic& d = context.ReportAbout(
              *target_model, Code::LR309, transition.span,
              "parameter `" + name + "` of " + Where(model) + " is " +
                  DescribeType(outer->type) + ", but `" + transition.target.name +
                  "` expects " + DescribeType(param.type) + " for its `" + name + "`");
          d.notes.push_back({"the net's parameter is declared here", outer->decl->span});
          d.notes.push_back({"the node's parameter is declared here", param.decl->span});
          d.help = "assign `" + name + "` explicitly on this transition";
        }
        continue;
      }
      // A parameter whose type did not resolve (LR101 where it is declared) cannot be given.
      if (param.decl->default_value || param.type.is_error()) continue;
      Diagnostic& d = context.ReportAbout(
          *target_model, Code::LR303, transition.span,
          "parameter `" + name + "` of `" + transition.target.name + "` (" +
              std::string(Spelling(target_model->kind)) + " `" + target_model->name +
              "`) is not assigned on this transition");
      d.notes.push_back({"`" + name + "` is declared here without a default", param.decl->span});
      d.notes.push_back({"no assignment, no parameter `" + name + "` of " + Where(model) +
                             " to propagate, no default",
                         Span{}});
      d.help = "add `(" + name + " = " + ExampleValue(param.type) + ")` to the transition";
    }
  }

  for (const ParamInfo& param : info.params) {
    if (used.contains(param.decl->name.name)) continue;
    Diagnostic& d = context.sink.Report(Code::LR308, param.decl->name.span,
                                        "parameter `" + param.decl->name.name + "` of " +
                                            Where(model) + " is never used");
    d.help = "use it in an assignment, give a node a parameter of the same name, or remove it";
  }
}

}  // namespace lr::internal
