// Actions (docs/language.md, Actions). Sections are accepted in any order so that one misplaced section
// gives one precise LR003 instead of a cascade; the order of the grammar is then enforced.
#include "frontend/internal/parser_impl.h"

namespace lr::internal {
namespace {

enum class Section { kParameters = 0, kExecution, kEntry, kExit, kDuration };

std::string_view SectionName(Section section) {
  switch (section) {
    case Section::kParameters: return "parameters";
    case Section::kExecution: return "execution";
    case Section::kEntry: return "entry";
    case Section::kExit: return "exit";
    case Section::kDuration: return "duration";
  }
  return "";
}

}  // namespace

ast::Action Parser::ParseAction() {
  ast::Action action;
  const std::uint32_t begin = current_.span.begin;
  Advance();  // `action`
  if (auto name = ParseIdentifier("as the action name")) action.name = std::move(*name);
  const std::size_t findings_before = sink_.diagnostics().size();
  int last_section = -1;
  bool has_execution = false;
  auto order_check = [&](Section section, Span span) {
    const int index = static_cast<int>(section);
    const bool repeatable = section == Section::kEntry || section == Section::kExit;
    if (index < last_section || (index == last_section && !repeatable)) {
      Diagnostic& d = sink_.Report(
          Code::LR003, span,
          "expected the sections of an action in the order `parameters`, `execution`, `entry`, "
          "`exit`, `duration`, found `" + std::string(SectionName(section)) + "` after `" +
              std::string(SectionName(static_cast<Section>(last_section))) + "`");
      if (index == last_section) d.message = "expected one `" + std::string(SectionName(section)) +
                                             "` section, found a second one";
    }
    last_section = std::max(last_section, index);
  };
  ParseBlock("action `" + action.name.name + "`", BlockKind::kModel, [&]() {
    const Span span = current_.span;
    switch (current_.kind) {
      case TokenKind::kParameters:
        order_check(Section::kParameters, span);
        action.parameters = ParseParameterBlock();
        return !panic_;
      case TokenKind::kExecution: {
        order_check(Section::kExecution, span);
        has_execution = true;
        const std::uint32_t block_begin = current_.span.begin;
        Advance();
        ParseBlock("`execution`", BlockKind::kSection, [&]() {
          const std::uint32_t statement_begin = current_.span.begin;
          ast::ExprPtr expr = ParseExpression();
          if (panic_ || !Expect(TokenKind::kSemicolon, "after the call")) {
            // Keep a placeholder so that later checks know the block was not empty.
            action.execution.push_back(ast::Statement{MakeError(SpanFrom(statement_begin)),
                                                      SpanFrom(statement_begin)});
            return false;
          }
          action.execution.push_back(ast::Statement{std::move(expr), SpanFrom(statement_begin)});
          return true;
        });
        action.execution_span = SpanFrom(block_begin);
        return true;
      }
      case TokenKind::kEntry: {
        order_check(Section::kEntry, span);
        const std::uint32_t rule_begin = current_.span.begin;
        Advance();
        if (!Expect(TokenKind::kColon, "after `entry`")) return false;
        ast::ExprPtr condition = ParseExpression();
        if (panic_ || !Expect(TokenKind::kSemicolon, "after the entry rule")) return false;
        action.entries.push_back(ast::EntryRule{std::move(condition), SpanFrom(rule_begin)});
        return true;
      }
      case TokenKind::kExit: {
        order_check(Section::kExit, span);
        const std::uint32_t rule_begin = current_.span.begin;
        Advance();
        ast::ExitRule rule;
        auto outcome = ParseIdentifier("as the outcome name");
        if (!outcome) return false;
        rule.outcome = std::move(*outcome);
        if (Accept(TokenKind::kLeftParen)) {
          const std::uint32_t p_begin = previous_end() - 1;
          if (!ExpectWord("p", "in an outcome likelihood `(p = …)`")) return false;
          if (!Expect(TokenKind::kAssign, "after `p`")) return false;
          if (!At(TokenKind::kIntLiteral) && !At(TokenKind::kDoubleLiteral)) {
            ErrorExpected("number", "as the likelihood");
            return false;
          }
          Token number = Advance();
          rule.likelihood = number.number;
          rule.likelihood_spelling = std::string(number.text);
          if (!Expect(TokenKind::kRightParen, "to close the likelihood")) return false;
          rule.likelihood_span = SpanFrom(p_begin);
        }
        if (!Expect(TokenKind::kColon, "after the outcome")) return false;
        rule.condition = ParseExpression();
        if (panic_ || !Expect(TokenKind::kSemicolon, "after the exit rule")) return false;
        rule.span = SpanFrom(rule_begin);
        action.exits.push_back(std::move(rule));
        return true;
      }
      case TokenKind::kDuration: {
        order_check(Section::kDuration, span);
        const std::uint32_t rule_begin = current_.span.begin;
        Advance();
        action.duration = ParseExpression();
        if (panic_ || !Expect(TokenKind::kSemicolon, "after the duration")) return false;
        action.duration_span = SpanFrom(rule_begin);
        return true;
      }
      default:
        ErrorExpected("`parameters`, `execution`, `entry`, `exit` or `duration`",
                      "in an action");
        return false;
    }
  });
  const Span close = Span{id_, previous_end(), previous_end()};
  action.span = SpanFrom(begin);
  // A missing section is only news when the body had no syntax error that could explain it.
  const bool body_clean = sink_.diagnostics().size() == findings_before;
  if (body_clean && !has_execution) {
    sink_.Report(Code::LR003, Span{id_, close.begin, close.begin},
                 "expected an `execution` block in action `" + action.name.name + "`");
  } else if (body_clean && action.exits.empty()) {
    sink_.Report(Code::LR003, Span{id_, close.begin, close.begin},
                 "expected at least one `exit` rule in action `" + action.name.name +
                     "`; the exit rules are the action's outcomes");
  }
  return action;
}

}  // namespace lr::internal
