// Actions: parameters, outcomes, the execution call (LR205), rules (LR208, LR306), the duration,
// outcome likelihoods (LR501) and unused parameters (LR308).
#include <cmath>
#include <set>

#include "analysis/internal/fix_edits.h"
#include "analysis/internal/resolve_context.h"

namespace lr::internal {
namespace {

const ast::Action& ActionOf(const ModelSymbol& model) {
  return std::get<ast::Action>(model.file->model);
}

std::string Where(const ModelSymbol& model) { return "action `" + model.name + "`"; }

}  // namespace

void ResolveActionInterface(ResolveContext& context, const ModelSymbol& model) {
  FileScope& scope = *context.scopes[model.file_index];
  const ast::Action& action = ActionOf(model);
  ModelInfo& info = context.program.info(&model);
  info.params = context.ResolveParameters(action.parameters, scope, true, Where(model));
  for (std::size_t i = 0; i < action.exits.size(); ++i) {
    const ast::ExitRule& exit = action.exits[i];
    if (exit.outcome.name.empty()) continue;
    if (info.HasOutcome(exit.outcome.name)) {
      Diagnostic& d = context.sink.Report(Code::LR102, exit.outcome.span,
                                          "outcome `" + exit.outcome.name +
                                              "` is declared twice in " + Where(model));
      for (std::size_t k = 0; k < i; ++k) {
        if (action.exits[k].outcome.name == exit.outcome.name) {
          d.notes.push_back({"first declared here", action.exits[k].outcome.span});
          break;
        }
      }
      const ast::ExitRule* before = i > 0 ? &action.exits[i - 1] : nullptr;
      if (before != nullptr && before->outcome.name == exit.outcome.name && before->condition &&
          exit.condition && !before->likelihood && !exit.likelihood) {
        // Right after the first: joining the conditions keeps what the rules mean.
        d.help = "exits are tried in order, so the second rule for `" + exit.outcome.name +
                 "` only adds a case; join the conditions with `||`";
        const std::string_view text =
            context.program.models().sources.file(model.file->file).text();
        const Span second = exit.condition->span;
        const std::string condition(text.substr(second.begin, second.end - second.begin));
        const Fix removal = RemoveItem(text, exit.span, "");
        const Span first = before->condition->span;
        if (first.end <= removal.span.begin) {
          d.fix = Fix{Span{first.file, first.end, removal.span.end},
                      " || " + condition +
                          std::string(text.substr(first.end, removal.span.begin - first.end)),
                      "join the conditions: `… || " + condition + "`"};
        }
      } else {
        d.help = "exits are tried in order, so the second rule for `" + exit.outcome.name +
                 "` only adds a case after the rules before it; join the conditions with `||` "
                 "where the outcome is to be tried";
      }
      continue;
    }
    info.outcomes.push_back(exit.outcome.name);
  }
}

void CheckActionBody(ResolveContext& context, const ModelSymbol& model) {
  const ast::Action& action = ActionOf(model);
  ModelInfo& info = context.program.info(&model);
  std::set<std::string> used;
  ExprEnv env;
  env.params = info.params;
  env.where = Where(model);
  env.used_params = &used;

  // Execution: exactly one robot API call (LR205).
  env.calls = &info.execution_calls;
  bool execution_unreadable = false;  // an error inside already explains a missing call
  for (const ast::Statement& statement : action.execution) {
    execution_unreadable |= context.checker.Check(*statement.expr, env).is_error();
    const auto* member = std::get_if<ast::MemberExpr>(&statement.expr->node);
    if (member == nullptr || !member->is_call) {
      execution_unreadable = true;
      if (!std::holds_alternative<ast::ErrorExpr>(statement.expr->node)) {
        context.sink.Report(Code::LR205, statement.expr->span,
                            "the execution of " + Where(model) +
                                " holds an expression that is not a method call");
      }
    }
  }
  std::vector<const CallSite*> robot_calls;
  for (const CallSite& call : info.execution_calls) {
    if (call.robot_api) robot_calls.push_back(&call);
  }
  if (robot_calls.empty() && (!action.execution_span.valid() || execution_unreadable)) {
    // No readable execution block: the parser or the checker already said why.
  } else if (robot_calls.empty()) {
    Diagnostic& d = context.sink.Report(
        Code::LR205, action.execution_span,
        "the execution of " + Where(model) + " calls no robot API method");
    d.help = "call exactly one method of a robot API parameter, e.g. `arm.moveTo(target, speed);`";
  } else if (robot_calls.size() > 1) {
    Diagnostic& d = context.sink.Report(
        Code::LR205, robot_calls[1]->span,
        "the execution of " + Where(model) + " calls " + std::to_string(robot_calls.size()) +
            " robot API methods; an action makes exactly one call");
    d.notes.push_back({"the first call is here", robot_calls[0]->span});
    d.help = "split the action into one action per call and connect them in a skill";
  }

  // Entry and exit rules: boolean conditions that only query sensors (LR306, LR208).
  env.calls = &info.rule_calls;
  auto check_rule = [&](const ast::Expr& condition, std::string_view what) {
    const std::size_t first_call = info.rule_calls.size();
    const Type type = context.checker.Check(condition, env);
    if (!type.is_error() && type.kind != Type::Kind::kBoolean) {
      context.sink.Report(Code::LR306, condition.span,
                          std::string(what) + " is " + DescribeType(type) +
                              ", not a boolean condition");
    }
    for (std::size_t c = first_call; c < info.rule_calls.size(); ++c) {
      const CallSite& call = info.rule_calls[c];
      if (!call.robot_api || call.method->stereotypes.Has("sensor")) continue;
      const std::string kind = call.method->stereotypes.names.empty()
                                   ? std::string("no stereotype")
                                   : "`<<" + call.method->stereotypes.names[0].name + ">>`";
      Diagnostic& d = context.sink.Report(
          Code::LR208, call.span,
          std::string(what) + " calls `" + call.interface->decl->name.name + "." +
              call.method->name.name + "`, which has " + kind +
              "; rules may only query `<<sensor>>` methods");
      d.notes.push_back({"declared here", call.method->span});
      d.help = "a rule must not move the robot; move the call into the execution block of an "
               "action";
    }
  };
  for (const ast::EntryRule& entry : action.entries) {
    check_rule(*entry.condition, "the entry rule");
  }
  for (const ast::ExitRule& exit : action.exits) {
    check_rule(*exit.condition, "the exit rule `" + exit.outcome.name + "`");
  }

  if (action.duration) {
    env.calls = nullptr;
    const Type type = context.checker.Check(*action.duration, env);
    context.checker.CheckAssignable(Type::Quantity(Dimension::Of(0, 0, 1, 0)), type,
                                    *action.duration, Code::LR301, "`duration`");
  }

  // Likelihoods (LR501): all exits or none, summing to 1.
  std::size_t with_likelihood = 0;
  double sum = 0;
  const ast::ExitRule* first_with = nullptr;
  const ast::ExitRule* first_without = nullptr;
  for (const ast::ExitRule& exit : action.exits) {
    if (exit.likelihood) {
      ++with_likelihood;
      sum += *exit.likelihood;
      if (!first_with) first_with = &exit;
      if (*exit.likelihood < 0 || *exit.likelihood > 1) {
        context.sink.Report(Code::LR501, exit.likelihood_span,
                            "likelihood " + exit.likelihood_spelling + " of outcome `" +
                                exit.outcome.name + "` is outside [0, 1]");
      }
    } else if (!first_without) {
      first_without = &exit;
    }
  }
  if (with_likelihood > 0 && first_without != nullptr) {
    Diagnostic& d = context.sink.Report(
        Code::LR501, first_without->outcome.span,
        "outcome `" + first_without->outcome.name + "` of " + Where(model) +
            " has no likelihood, but other exits have one; give all exits a `(p = …)` or none");
    d.notes.push_back({"a likelihood is given here", first_with->likelihood_span});
  } else if (with_likelihood > 0 && std::abs(sum - 1.0) > 1e-9) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.10g", sum);
    Diagnostic& d = context.sink.Report(
        Code::LR501, first_with->likelihood_span,
        "the outcome likelihoods of " + Where(model) + " sum to " + buffer + ", not 1");
    d.help = "make the likelihoods of all exits add up to 1";
  }

  // LR308: parameters nothing reads.
  for (const ParamInfo& param : info.params) {
    if (used.contains(param.decl->name.name)) continue;
    Diagnostic& d = context.sink.Report(Code::LR308, param.decl->name.span,
                                        "parameter `" + param.decl->name.name + "` of " +
                                            Where(model) + " is never used");
    d.help = "use it in the execution or a rule, or remove it";
  }
}

}  // namespace lr::internal
