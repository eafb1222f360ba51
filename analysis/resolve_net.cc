// Skills, tasks and processes: nodes and their layers (LR201–LR203), transitions (LR104,
// LR408), assignments (LR206, LR304, LR307, types) and parameter propagation (LR303, LR309),
// unused parameters (LR308).
#include <algorithm>
#include <cctype>
#include <set>

#include "analysis/internal/closest_name.h"
#include "analysis/internal/fix_edits.h"
#include "analysis/internal/name_index.h"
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

// Removes assignment `i` of `transition`: with a comma beside it, or with its parentheses when
// it is the only one. Nothing when the text around it is not as expected.
std::optional<Fix> RemoveAssignment(std::string_view text, const ast::Transition& transition,
                                    std::size_t i, std::string title) {
  const auto& assignments = transition.assignments;
  if (assignments.size() > 1) {
    std::vector<Span> spans;
    for (const ast::Assignment& a : assignments) spans.push_back(a.span);
    return RemoveListItem(spans, i, std::move(title));
  }
  std::uint32_t close = assignments[i].span.end;
  while (close < text.size() && std::isspace(static_cast<unsigned char>(text[close]))) ++close;
  if (close >= text.size() || text[close] != ')') return std::nullopt;
  return Fix{Span{assignments[i].span.file, transition.target.span.end, close + 1}, "",
             std::move(title)};
}

// "did you mean" for the misspelt node or outcome of a transition's source, which would then be
// `node:outcome`: the rename, unless another transition takes `node:outcome` already (LR405
// after the rename), which the help then says instead.
void HelpWithNearSource(Diagnostic& d, const ast::Net& net, const ast::TransitionSource& source,
                        const std::string& node, const std::string& outcome, Span misspelt,
                        const std::string& old_name) {
  const std::string& best = misspelt == source.node.span ? node : outcome;
  d.help = "did you mean `" + best + "`?";
  for (const ast::Transition& t : net.transitions) {
    for (const ast::TransitionSource& s : t.sources) {
      if (&s != &source && s.node.name == node && !outcome.empty() && s.outcome &&
          s.outcome->name == outcome) {
        d.help =
            "did you mean `" + best + "`? `" + node + ":" + outcome + "` has a transition already";
        return;
      }
    }
  }
  d.fix = RenameFix(misspelt, old_name, best);
}

// LR408's help and fix: the source names the outcome no other transition takes (then every
// outcome has one transition); when several are left, the first is written here and each of
// the others gets a transition of its own, to the outcome of the net that LR404 would propose.
void HelpWithOmittedOutcome(Diagnostic& d, std::string_view text, const ast::Net& net,
                            const ast::Transition& transition, std::size_t source_index,
                            const std::vector<std::string>& outcomes,
                            const std::vector<std::string>& net_outcomes) {
  const ast::TransitionSource& source = transition.sources[source_index];
  const std::string& node = source.node.name;
  std::set<std::string> handled;
  for (const ast::Transition& t : net.transitions) {
    for (const ast::TransitionSource& s : t.sources) {
      if (&s != &source && s.outcome && s.node.name == node) handled.insert(s.outcome->name);
    }
  }
  std::vector<std::string> remaining;
  for (const std::string& o : outcomes) {
    if (!handled.contains(o)) remaining.push_back(o);
  }
  if (remaining.empty()) {
    if (transition.sources.size() == 1) {
      d.help = "every outcome of `" + node + "` has a transition of its own; remove this one";
      d.fix = RemoveItem(text, transition.span, "remove the transition");
    } else {
      d.help = "every outcome of `" + node + "` has a transition of its own; remove `" + node +
               "` from this one";
      std::vector<Span> spans;
      for (const ast::TransitionSource& s : transition.sources) spans.push_back(s.span);
      d.fix = RemoveListItem(spans, source_index, "remove `" + node + "`");
    }
    return;
  }
  const std::string first = node + ":" + remaining[0];
  if (remaining.size() == 1) {
    d.help = "write `" + first + "` (one transition per outcome)";
    d.fix = ReplaceFix(source.span, first, "write `" + first + "`");
    return;
  }
  std::vector<std::string> lines;
  for (std::size_t i = 1; i < remaining.size(); ++i) {
    const std::optional<std::string> target =
        HandlingOutcome(remaining[i], remaining[i] == outcomes[0], net_outcomes);
    if (!target) {
      d.help = "write `" + first + "` and give the other outcomes of `" + node +
               "` transitions of their own (one transition per outcome)";
      return;
    }
    lines.push_back(node + ":" + remaining[i] + " -> " + *target + ";");
  }
  const std::string title = "write `" + first + "` and add " + JoinQuoted(lines);
  d.help = title + " (one transition per outcome)";
  // One edit from the source to where the new lines go, the text between kept.
  const Fix insert = InsertLinesAfter(source.span.file, text, transition.span.end,
                                      transition.span.begin, lines, "");
  d.fix =
      Fix{Span{source.span.file, source.span.begin, insert.span.begin},
          first + std::string(text.substr(source.span.end, insert.span.begin - source.span.end)) +
              insert.replacement,
          title};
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
  const std::string_view text = context.program.models().sources.file(model.file->file).text();
  const LayerRule rule = RuleFor(model.kind);
  std::set<std::string> used;

  // Nodes.
  info.node_models.assign(net.nodes.size(), nullptr);
  NameIndex node_index(net.nodes.size(), [&net](int i) -> std::string_view {
    return net.nodes[static_cast<std::size_t>(i)].name.name;
  });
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
    if (auto [first, inserted] = node_index.TryEmplace(static_cast<int>(n)); !inserted) {
      Diagnostic& d = context.sink.Report(Code::LR102, node.name.span,
                                          "node `" + node.name.name + "` is declared twice in " +
                                              Where(model));
      d.notes.push_back(
          {"first declared here", net.nodes[static_cast<std::size_t>(first)].name.span});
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
    const int index = node_index.Find(name);
    return index < 0 ? nullptr : &net.nodes[static_cast<std::size_t>(index)];
  };
  auto model_of = [&](const ast::NetNode* node) {
    return info.node_models[static_cast<std::size_t>(node - net.nodes.data())];
  };

  // The node names for suggestions, made on the first finding that needs them (a net of
  // 100,000 nodes without findings never copies them).
  std::vector<std::string> node_names;
  auto all_node_names = [&]() -> const std::vector<std::string>& {
    if (node_names.empty()) {
      node_names.reserve(net.nodes.size());
      for (const ast::NetNode& node : net.nodes) node_names.push_back(node.name.name);
    }
    return node_names;
  };

  ExprEnv env;
  env.params = info.params;
  env.where = Where(model);
  env.used_params = &used;
  std::vector<CallSite> calls;
  env.calls = &calls;

  auto index_of = [&](const ast::NetNode* node) {
    return node == nullptr ? -1 : static_cast<int>(node - net.nodes.data());
  };
  info.target_nodes.clear();
  info.target_nodes.reserve(net.transitions.size());
  info.source_nodes.clear();
  for (const ast::Transition& transition : net.transitions) {
    // Sources.
    for (std::size_t s = 0; s < transition.sources.size(); ++s) {
      const ast::TransitionSource& source = transition.sources[s];
      const ast::NetNode* node = find_node(source.node.name);
      info.source_nodes.push_back(index_of(node));
      if (node == nullptr) {
        Diagnostic& d = context.sink.Report(Code::LR104, source.node.span,
                                            "transition from unknown node `" + source.node.name +
                                                "` in " + Where(model));
        if (std::string best = ClosestName(source.node.name, all_node_names()); !best.empty()) {
          HelpWithNearSource(d, net, source, best, source.outcome ? source.outcome->name : "",
                             source.node.span, source.node.name);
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
          if (std::string best = ClosestName(source.outcome->name, node_info.outcomes);
              !best.empty()) {
            HelpWithNearSource(d, net, source, source.node.name, best, source.outcome->span,
                               source.outcome->name);
          }
        }
      } else if (node_info.outcomes.size() > 1) {
        Diagnostic& d = context.ReportAbout(
            *node_model, Code::LR408, source.span,
            "transition from `" + source.node.name + "` names no outcome, but " +
                std::string(Spelling(node_model->kind)) + " `" + node_model->name + "` has " +
                std::to_string(node_info.outcomes.size()) + ": " +
                JoinQuoted(node_info.outcomes));
        HelpWithOmittedOutcome(d, text, net, transition, s, node_info.outcomes, info.outcomes);
      }
    }
    // Target.
    const ast::NetNode* target = find_node(transition.target.name);
    info.target_nodes.push_back(index_of(target));
    const bool target_is_outcome = target == nullptr && info.HasOutcome(transition.target.name);
    if (target == nullptr && !target_is_outcome) {
      Diagnostic& d = context.sink.Report(Code::LR104, transition.target.span,
                                          "transition to `" + transition.target.name +
                                              "`, which is neither a node nor an outcome of " +
                                              Where(model));
      if (!info.outcomes.empty()) {
        d.notes.push_back({"the outcomes are " + JoinQuoted(info.outcomes), net.outcomes_span});
      }
      // A start transition, or one with assignments, leads to a node.
      std::vector<std::string> targets = all_node_names();
      if (!transition.from_start && transition.assignments.empty()) {
        targets.insert(targets.end(), info.outcomes.begin(), info.outcomes.end());
      }
      if (std::string best = ClosestName(transition.target.name, targets); !best.empty()) {
        d.help = "did you mean `" + best + "`?";
        d.fix = RenameFix(transition.target.span, transition.target.name, best);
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
    for (std::size_t a = 0; a < transition.assignments.size(); ++a) {
      const ast::Assignment& assignment = transition.assignments[a];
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
        d.help = "remove the second assignment";
        d.fix =
            RemoveAssignment(text, transition, a,
                             "remove the second assignment to `" + assignment.parameter.name + "`");
        continue;
      }
      if (target_is_outcome) {
        Diagnostic& d = context.sink.Report(
            Code::LR304, assignment.parameter.span,
            "assignment to `" + assignment.parameter.name + "` on a transition to the outcome `" +
                transition.target.name + "`; outcomes have no parameters");
        d.help = "remove the assignment";
        d.fix = RemoveAssignment(text, transition, a,
                                 "remove the assignment to `" + assignment.parameter.name + "`");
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
        // A near name the transition does not assign yet and may assign, else the assignment
        // goes.
        std::vector<std::string> assignable;
        for (const ParamInfo& p : target_info->params) {
          const std::string& name = p.decl->name.name;
          const bool assigned_here = std::any_of(
              transition.assignments.begin(), transition.assignments.end(),
              [&](const ast::Assignment& other) { return other.parameter.name == name; });
          if (!p.type.is_robot_api() && !assigned_here) assignable.push_back(name);
        }
        if (std::string best = ClosestName(assignment.parameter.name, assignable); !best.empty()) {
          d.help = "did you mean `" + best + "`?";
          d.fix = RenameFix(assignment.parameter.span, assignment.parameter.name, best);
        } else {
          d.help = "remove the assignment";
          d.fix = RemoveAssignment(text, transition, a,
                                   "remove the assignment to `" + assignment.parameter.name + "`");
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
