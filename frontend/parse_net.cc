// Skills, tasks and processes (docs/language.md).
#include <algorithm>

#include "frontend/internal/parser_impl.h"

namespace lr::internal {
namespace {

// Room for the nodes and transitions of a net whose text is `rest` (the file from the net's
// keyword on), so that their vectors are allocated once: a net of 100,000 nodes otherwise copies
// its 600,000 transitions some twenty times while the vector grows, and every small net
// reallocates five times. Every transition has a `->` and ends in a `;`, every node ends in a
// `;`; comments may add a few. The room is bounded by the text's size (a transition written in
// fewer than 32 bytes is rare) so that hostile input, a comment of a million `->`, reserves
// about 4 bytes per byte of text for each vector, untouched.
void ReserveNet(std::string_view rest, ast::Net& net) {
  std::size_t arrows = 0;
  std::size_t semicolons = 0;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const char c = rest[i];
    semicolons += c == ';';
    arrows += c == '-' && i + 1 < rest.size() && rest[i + 1] == '>';
  }
  const std::size_t nodes = semicolons > arrows ? semicolons - arrows : 0;
  const std::size_t bound = rest.size() / 32;
  net.transitions.reserve(std::min(arrows, bound));
  net.nodes.reserve(std::min(nodes, bound));
}

}  // namespace

ast::Net Parser::ParseNet() {
  ast::Net net;
  const std::uint32_t begin = current_.span.begin;
  ReserveNet(file_.text().substr(begin), net);
  net.kind = At(TokenKind::kSkill)  ? ast::NetKind::kSkill
             : At(TokenKind::kTask) ? ast::NetKind::kTask
                                    : ast::NetKind::kProcess;
  Advance();
  if (auto name = ParseIdentifier("as the model name")) net.name = std::move(*name);
  const std::string what = std::string(Spelling(net.kind)) + " `" + net.name.name + "`";
  bool seen_outcomes = false;
  bool seen_node_or_transition = false;
  bool seen_transition = false;
  ParseBlock(what, BlockKind::kModel, [&]() {
    if (At(TokenKind::kParameters)) {
      if (net.parameters.present || seen_outcomes || seen_node_or_transition) {
        sink_.Report(Code::LR003, current_.span,
                     "expected `parameters` once, first in the net, found it here");
      }
      net.parameters = ParseParameterBlock();
      return !panic_;
    }
    if (At(TokenKind::kOutcomes)) {
      if (seen_outcomes || seen_node_or_transition) {
        sink_.Report(Code::LR003, current_.span,
                     "expected `outcomes` once, before the nodes and transitions, found it here");
      }
      seen_outcomes = true;
      const std::uint32_t outcomes_begin = current_.span.begin;
      Advance();
      do {
        auto outcome = ParseIdentifier("as an outcome name");
        if (!outcome) return false;
        net.outcomes.push_back(std::move(*outcome));
      } while (Accept(TokenKind::kComma));
      if (!Expect(TokenKind::kSemicolon, "after the outcomes")) return false;
      net.outcomes_span = SpanFrom(outcomes_begin);
      return true;
    }
    if (!seen_outcomes && !seen_node_or_transition && !panic_) {
      sink_.Report(Code::LR003, current_.span,
                   "expected `outcomes` before the nodes and transitions of " +
                       std::string(Spelling(net.kind)) + " `" + net.name.name + "`");
    }
    seen_outcomes = true;
    seen_node_or_transition = true;
    // A node is `Model name;` (or `a.b.Model name;`); anything else starting with an identifier
    // or `start` is a transition.
    const bool is_node =
        At(TokenKind::kIdentifier) &&
        (lookahead().kind == TokenKind::kIdentifier || lookahead().kind == TokenKind::kDot);
    if (is_node) {
      if (seen_transition) {
        // Reported and skipped: a misplaced node would only cause findings about itself.
        ErrorExpected("a transition", "(nodes are declared before the first transition)");
        return false;
      }
      return ParseNetNode(net);
    }
    seen_transition = true;
    return ParseTransition(net);
  });
  net.span = SpanFrom(begin);
  return net;
}

bool Parser::ParseNetNode(ast::Net& net) {
  const std::uint32_t begin = current_.span.begin;
  ast::NetNode node;
  auto model = ParseQualifiedName("as the node's model");
  if (!model) return false;
  node.model = std::move(*model);
  auto name = ParseIdentifier("as the node name");
  if (!name) return false;
  node.name = std::move(*name);
  if (!Expect(TokenKind::kSemicolon, "after the node")) return false;
  node.span = SpanFrom(begin);
  net.nodes.push_back(std::move(node));
  return true;
}

bool Parser::ParseTransition(ast::Net& net) {
  const std::uint32_t begin = current_.span.begin;
  ast::Transition transition;
  if (At(TokenKind::kStart)) {
    transition.from_start = true;
    transition.start_span = current_.span;
    Advance();
  } else {
    do {
      const std::uint32_t source_begin = current_.span.begin;
      ast::TransitionSource source;
      auto node = ParseIdentifier("as the source node of a transition");
      if (!node) return false;
      source.node = std::move(*node);
      if (Accept(TokenKind::kColon)) {
        auto outcome = ParseIdentifier("as the outcome after `:`");
        if (!outcome) return false;
        source.outcome = std::move(*outcome);
      }
      source.span = SpanFrom(source_begin);
      transition.sources.push_back(std::move(source));
    } while (Accept(TokenKind::kComma));
  }
  if (!Expect(TokenKind::kArrow, "in the transition")) return false;
  auto target = ParseIdentifier("as the transition's target");
  if (!target) return false;
  transition.target = std::move(*target);
  if (Accept(TokenKind::kLeftParen)) {
    assignments_.clear();
    do {
      const std::uint32_t assign_begin = current_.span.begin;
      ast::Assignment assignment;
      auto parameter = ParseIdentifier("as the parameter to assign");
      if (!parameter) return false;
      assignment.parameter = std::move(*parameter);
      if (!Expect(TokenKind::kAssign, "after the parameter name")) return false;
      assignment.value = ParseExpression();
      if (panic_) return false;
      assignment.span = SpanFrom(assign_begin);
      assignments_.push_back(std::move(assignment));
    } while (Accept(TokenKind::kComma));
    if (!Expect(TokenKind::kRightParen, "to close the assignments")) return false;
    transition.assignments.reserve(assignments_.size());
    for (ast::Assignment& assignment : assignments_) {
      transition.assignments.push_back(std::move(assignment));
    }
  }
  if (!Expect(TokenKind::kSemicolon, "after the transition")) return false;
  transition.span = SpanFrom(begin);
  net.transitions.push_back(std::move(transition));
  return true;
}

}  // namespace lr::internal
