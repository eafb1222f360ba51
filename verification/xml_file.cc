// Findings at the lines of an XML robot description, and the number syntax of its attributes.
#include <algorithm>
#include <charconv>
#include <cmath>

#include "frontend/lexer.h"
#include "verification/internal/urdf_loader.h"

namespace lr::verification::detail {

XmlFile::XmlFile(const SourceManager& sources, FileId file, DiagnosticSink& sink, Span named_at,
                 std::string named_note)
    : sources_(sources),
      file_(file),
      sink_(sink),
      named_at_(named_at),
      named_note_(std::move(named_note)) {}

Span XmlFile::SpanAt(std::size_t offset) const {
  const std::string_view text = this->text();
  offset = std::min(offset, text.size());
  // pugixml gives the offset of an element's name; the span starts at its `<`.
  if (offset > 0 && offset <= text.size() && text[offset - 1] == '<') --offset;
  std::size_t end = offset;
  while (end < text.size() && text[end] != '>' && text[end] != '\n') ++end;
  if (end < text.size() && text[end] == '>') ++end;
  // At least one byte, where the file has one: an empty file gets an empty span.
  return Span{file_, static_cast<std::uint32_t>(offset),
              static_cast<std::uint32_t>(std::max(end, std::min(offset + 1, text.size())))};
}

Span XmlFile::SpanOf(const pugi::xml_node& node) const {
  const std::ptrdiff_t offset = node.offset_debug();
  return SpanAt(offset < 0 ? 0 : static_cast<std::size_t>(offset));
}

std::uint32_t XmlFile::LineOf(const pugi::xml_node& node) const {
  return sources_.file(file_).Locate(SpanOf(node).begin).line;
}

Diagnostic& XmlFile::Report(Span span, std::string message) {
  ++errors_;
  Diagnostic& d = sink_.Report(Code::LR610, span, std::move(message));
  if (named_at_.valid()) d.notes.push_back({named_note_, named_at_});
  return d;
}

Diagnostic& XmlFile::Report(const pugi::xml_node& node, std::string message) {
  return Report(SpanOf(node), std::move(message));
}

std::optional<std::vector<double>> ParseNumbers(std::string_view text) {
  std::vector<double> values;
  std::size_t i = 0;
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (true) {
    while (i < text.size() && space(text[i])) ++i;
    if (i == text.size()) break;
    std::size_t end = i;
    while (end < text.size() && !space(text[end])) ++end;
    std::string_view word = text.substr(i, end - i);
    // from_chars takes no leading `+`, which XML numbers may have.
    if (word.size() > 1 && word[0] == '+' && word[1] != '-') word.remove_prefix(1);
    double value = 0;
    const auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (ec == std::errc::result_out_of_range) {
      value = word[0] == '-' ? -HUGE_VAL : HUGE_VAL;  // "1e999": not finite, reported as such
    } else if (ec != std::errc() || ptr != word.data() + word.size()) {
      return std::nullopt;
    }
    values.push_back(value);
    i = end;
  }
  return values;
}

Read ReadNumbers(XmlFile& file, const pugi::xml_node& node, const char* attribute,
                 std::size_t count, std::string_view owner, double* out) {
  const pugi::xml_attribute attr = node.attribute(attribute);
  if (!attr) return Read::kAbsent;
  const std::string_view value = attr.value();
  // Built only for a finding: most attributes are fine, and a URDF has many.
  auto what = [&] {
    return "`" + std::string(attribute) + "=\"" + std::string(value) + "\"` of " +
           std::string(owner);
  };
  const std::optional<std::vector<double>> numbers = ParseNumbers(value);
  if (!numbers) {
    file.Report(node, what() + " is not a list of numbers");
    return Read::kBad;
  }
  if (numbers->size() != count) {
    file.Report(node, what() + " has " + std::to_string(numbers->size()) + " number" +
                          (numbers->size() == 1 ? "" : "s") + "; it takes " +
                          std::to_string(count));
    return Read::kBad;
  }
  for (double x : *numbers) {
    if (!std::isfinite(x)) {
      file.Report(node, what() + " is not finite");
      return Read::kBad;
    }
  }
  std::copy(numbers->begin(), numbers->end(), out);
  return Read::kOk;
}

std::string ListNames(const std::vector<std::string>& names, std::size_t limit) {
  std::string out;
  const std::size_t shown = std::min(names.size(), limit);
  for (std::size_t i = 0; i < shown; ++i) {
    if (i > 0) out += (i + 1 == shown && shown == names.size()) ? " and " : ", ";
    out += "`" + names[i] + "`";
  }
  if (shown < names.size()) out += " and " + std::to_string(names.size() - shown) + " more";
  return out;
}

std::string ClosestName(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  // As the resolver's suggestions: within a quarter of the name's length, at least 2 edits.
  std::size_t best_distance = std::max<std::size_t>(2, name.size() / 4) + 1;
  std::size_t best_prefix = 0;
  auto common_prefix = [&](const std::string& candidate) {
    std::size_t n = 0;
    while (n < name.size() && n < candidate.size() && name[n] == candidate[n]) ++n;
    return n;
  };
  for (const std::string& candidate : candidates) {
    const std::size_t distance = EditDistance(name, candidate);
    // Between equally close names, the one that shares the longest start: `iiwa_link_e` lost a
    // letter of `iiwa_link_ee` rather than being a changed `iiwa_link_0`.
    const std::size_t prefix = common_prefix(candidate);
    if (distance < best_distance || (distance == best_distance && prefix > best_prefix)) {
      best_distance = distance;
      best_prefix = prefix;
      best = candidate;
    }
  }
  return best;
}

}  // namespace lr::verification::detail
