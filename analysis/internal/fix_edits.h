#pragma once
// The edits of the fixes the analyses attach to their findings (Diagnostic::fix): replacing a
// name, and adding or removing whole lines so that the file keeps its layout. Not for use
// outside analysis/.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "frontend/diagnostic.h"

namespace lr::internal {

/// Replaces the bytes of `span` by `text`.
inline Fix ReplaceFix(Span span, std::string text, std::string title) {
  return Fix{span, std::move(text), std::move(title)};
}

/// "replace `old` with `new`", the title of a did-you-mean fix.
inline Fix RenameFix(Span span, std::string_view old_name, const std::string& new_name) {
  return Fix{span, new_name, "replace `" + std::string(old_name) + "` with `" + new_name + "`"};
}

namespace edit_detail {

inline bool Blank(char c) { return c == ' ' || c == '\t'; }

// The first position after the blanks from `pos`.
inline std::uint32_t SkipBlanks(std::string_view text, std::uint32_t pos) {
  while (pos < text.size() && Blank(text[pos])) ++pos;
  return pos;
}

// The start of the line holding `pos`.
inline std::uint32_t LineBegin(std::string_view text, std::uint32_t pos) {
  while (pos > 0 && text[pos - 1] != '\n') --pos;
  return pos;
}

// Where the line holding `pos` ends: its `\r\n` or `\n`, or the end of the text.
inline std::uint32_t LineEnd(std::string_view text, std::uint32_t pos) {
  while (pos < text.size() && text[pos] != '\n') ++pos;
  if (pos < text.size() && pos > 0 && text[pos - 1] == '\r') --pos;
  return pos;
}

// The start of the next line after the line end at `at`, or the end of the text.
inline std::uint32_t PastNewline(std::string_view text, std::uint32_t at) {
  if (at < text.size() && text[at] == '\r') ++at;
  if (at < text.size() && text[at] == '\n') ++at;
  return at;
}

// True when the line starting at `begin` holds nothing but blanks (and is not the end).
inline bool BlankLine(std::string_view text, std::uint32_t begin) {
  const std::uint32_t after = SkipBlanks(text, begin);
  return after < text.size() && (text[after] == '\n' || text[after] == '\r');
}

// The newline the file uses.
inline std::string_view Newline(std::string_view text) {
  const auto at = text.find('\n');
  return at != std::string_view::npos && at > 0 && text[at - 1] == '\r' ? "\r\n" : "\n";
}

// True when only blanks, and perhaps a `//` comment, follow `pos` on its line.
inline bool RestOfLineIsEmpty(std::string_view text, std::uint32_t pos) {
  pos = SkipBlanks(text, pos);
  return pos >= text.size() || text[pos] == '\n' || text[pos] == '\r' ||
         text.substr(pos, 2) == "//";
}

// True when only blanks precede `pos` on its line.
inline bool OnlyBlanksBefore(std::string_view text, std::uint32_t pos) {
  for (std::uint32_t i = LineBegin(text, pos); i < pos; ++i) {
    if (!Blank(text[i])) return false;
  }
  return true;
}

}  // namespace edit_detail

/// The blanks that indent the line holding `pos`.
inline std::string IndentOf(std::string_view text, std::uint32_t pos) {
  const std::uint32_t begin = edit_detail::LineBegin(text, pos);
  return std::string(text.substr(begin, edit_detail::SkipBlanks(text, begin) - begin));
}

/// Inserts `lines` (without newlines) as lines of their own after the item ending at `end`,
/// indented as the line holding `indent_from`: after the end of the item's line (behind a
/// trailing `//` comment), or, when more follows the item on its line (a closing `}`), right
/// after the item on that line.
inline Fix InsertLinesAfter(FileId file, std::string_view text, std::uint32_t end,
                            std::uint32_t indent_from, const std::vector<std::string>& lines,
                            std::string title) {
  using namespace edit_detail;
  std::string inserted;
  if (!RestOfLineIsEmpty(text, end)) {
    for (const std::string& line : lines) inserted += " " + line;
    return Fix{Span{file, end, end}, std::move(inserted), std::move(title)};
  }
  const std::string indent = IndentOf(text, indent_from);
  for (const std::string& line : lines) inserted += std::string(Newline(text)) + indent + line;
  const std::uint32_t at = LineEnd(text, end);
  return Fix{Span{file, at, at}, std::move(inserted), std::move(title)};
}

inline Fix InsertLineAfter(FileId file, std::string_view text, std::uint32_t end,
                           std::uint32_t indent_from, const std::string& line, std::string title) {
  return InsertLinesAfter(file, text, end, indent_from, {line}, std::move(title));
}

/// Inserts `line` (no newline) as a line of its own before the item beginning at `begin`, with
/// the item's indentation; inline before it when more precedes it on its line.
inline Fix InsertLineBefore(FileId file, std::string_view text, std::uint32_t begin,
                            const std::string& line, std::string title) {
  using namespace edit_detail;
  if (!OnlyBlanksBefore(text, begin)) {
    return Fix{Span{file, begin, begin}, line + " ", std::move(title)};
  }
  const std::uint32_t at = LineBegin(text, begin);
  return Fix{Span{file, at, at}, IndentOf(text, begin) + line + std::string(Newline(text)),
             std::move(title)};
}

/// Removes the item at `span`: its whole line with the newline when nothing else is on it (but
/// a trailing `//` comment), and then also a blank line that would double the one before;
/// otherwise the item and the blanks after it.
inline Fix RemoveItem(std::string_view text, Span span, std::string title) {
  using namespace edit_detail;
  if (OnlyBlanksBefore(text, span.begin) && RestOfLineIsEmpty(text, span.end)) {
    const std::uint32_t begin = LineBegin(text, span.begin);
    std::uint32_t end = PastNewline(text, LineEnd(text, span.end));
    const bool blank_before = begin == 0 || BlankLine(text, LineBegin(text, begin - 1));
    if (blank_before && BlankLine(text, end)) end = PastNewline(text, LineEnd(text, end));
    return Fix{Span{span.file, begin, end}, "", std::move(title)};
  }
  return Fix{Span{span.file, span.begin, SkipBlanks(text, span.end)}, "", std::move(title)};
}

/// Removes item `i` of a comma-separated list of items (their spans, in order) with one of the
/// commas beside it: from the end of the item before, or, for the first, up to the next one.
inline Fix RemoveListItem(const std::vector<Span>& items, std::size_t i, std::string title) {
  const Span span = i > 0 ? Span{items[i].file, items[i - 1].end, items[i].end}
                          : Span{items[i].file, items[i].begin, items[i + 1].begin};
  return Fix{span, "", std::move(title)};
}

/// The net outcome a new transition for the node's outcome `outcome` leads to (LR404, LR408):
/// the net's outcome of the same name; for the node's first (success) outcome, the net's first
/// (success) outcome; for any other, the net's last outcome with `fail` in its name, else its
/// last outcome when that is not its success outcome. Nothing when the net has no outcome that
/// fits (an outcome other than the success one, handled by a net that can only succeed): that
/// needs a node that recovers or a new outcome, which only the user can decide.
inline std::optional<std::string> HandlingOutcome(std::string_view outcome,
                                                  bool is_nodes_first_outcome,
                                                  const std::vector<std::string>& net_outcomes) {
  for (const std::string& o : net_outcomes) {
    if (o == outcome) return o;
  }
  if (net_outcomes.empty()) return std::nullopt;
  if (is_nodes_first_outcome) return net_outcomes.front();
  std::optional<std::string> failing;
  for (const std::string& o : net_outcomes) {
    if (o.find("fail") != std::string::npos) failing = o;
  }
  if (failing) return failing;
  if (net_outcomes.size() >= 2) return net_outcomes.back();
  return std::nullopt;
}

}  // namespace lr::internal
