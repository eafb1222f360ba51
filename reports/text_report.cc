#include "reports/text_report.h"

#include <algorithm>

#include "reports/location.h"

namespace lr {
namespace {

constexpr std::size_t kMaxShownLine = 160;

// A source line made safe to print: tabs become spaces, control bytes and invalid UTF-8 become
// `?`. Returns the display columns of each code point so carets line up.
struct DisplayLine {
  std::string text;
  std::vector<std::size_t> column_of;  // display column for each code point index
  std::vector<std::size_t> byte_of;    // byte offset in the source line of each code point
};

DisplayLine MakeDisplayLine(std::string_view line) {
  DisplayLine display;
  std::size_t column = 0;
  for (std::size_t i = 0; i < line.size();) {
    const auto c = static_cast<unsigned char>(line[i]);
    display.column_of.push_back(column);
    display.byte_of.push_back(i);
    std::size_t len = 1;
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) len = 3;
    else if (c >= 0xF0 && c <= 0xF4) len = 4;
    bool valid = c >= 0x80 ? i + len <= line.size() && len > 1 : true;
    for (std::size_t k = 1; valid && k < len; ++k) {
      valid = (static_cast<unsigned char>(line[i + k]) & 0xC0) == 0x80;
    }
    if (c == '\t') {
      display.text += "    ";
      column += 4;
      i += 1;
    } else if (c < 0x20 || c == 0x7F || !valid) {
      display.text += '?';
      column += 1;
      i += 1;
    } else {
      display.text.append(line.substr(i, len));
      column += 1;
      i += len;
    }
  }
  display.column_of.push_back(column);
  display.byte_of.push_back(line.size());
  return display;
}

void AppendSnippet(std::string& out, const SourceManager& sources, Span span) {
  if (!span.valid()) return;
  const SourceFile& file = sources.file(span.file);
  const LineCol start = file.Locate(span.begin);
  const LineCol end = file.Locate(span.end);
  std::string_view line = file.Line(start.line);
  std::size_t first = start.column - 1;
  std::size_t last = end.line == start.line ? end.column - 1 : static_cast<std::size_t>(-1);
  // Very long lines (minified or binary input) are cut to a window around the span.
  std::string prefix;
  std::string suffix;
  DisplayLine display = MakeDisplayLine(line);
  std::size_t count = display.column_of.size() - 1;
  if (count > kMaxShownLine) {
    const std::size_t window_begin = first > 40 ? std::min(first - 40, count) : 0;
    const std::size_t window_end = std::min(count, window_begin + kMaxShownLine);
    line = line.substr(display.byte_of[window_begin],
                       display.byte_of[window_end] - display.byte_of[window_begin]);
    if (window_begin > 0) prefix = "…";
    if (window_end < count) suffix = "…";
    first -= std::min(first, window_begin);
    if (last != static_cast<std::size_t>(-1)) last -= std::min(last, window_begin);
    display = MakeDisplayLine(line);
    count = display.column_of.size() - 1;
  }
  first = std::min(first, count);
  last = std::min(last, count);
  if (last < first) last = first;
  const std::size_t from_column = display.column_of[first] + (prefix.empty() ? 0 : 1);
  const std::size_t to_column = display.column_of[last] + (prefix.empty() ? 0 : 1);
  display.text = prefix + display.text + suffix;
  const std::string number = std::to_string(start.line);
  const std::size_t width = std::max<std::size_t>(5, number.size() + 1);
  out += std::string(width - number.size(), ' ') + number + " | " + display.text + "\n";
  out += std::string(width, ' ') + " | " + std::string(from_column, ' ') + "^";
  if (to_column > from_column + 1) out += std::string(to_column - from_column - 1, '~');
  out += "\n";
}

}  // namespace

std::string RenderText(const std::vector<Diagnostic>& diagnostics, const SourceManager& sources,
                       const TextReportOptions& options) {
  std::string out;
  auto paint = [&](std::string_view text, std::string_view code) {
    if (!options.color) return std::string(text);
    return "\x1b[" + std::string(code) + "m" + std::string(text) + "\x1b[0m";
  };
  for (const Diagnostic& d : diagnostics) {
    const std::string location = FormatLocation(sources, d.span);
    if (!location.empty()) out += paint(location + ": ", "1");
    const std::string_view severity = SeverityName(d.severity);
    const std::string_view color = d.severity == Severity::kError     ? "1;31"
                                   : d.severity == Severity::kWarning ? "1;33"
                                                                      : "1;36";
    out += paint(std::string(severity) + "[" + std::string(Info(d.code).name) + "]", color);
    out += ": " + d.message + "\n";
    AppendSnippet(out, sources, d.span);
    for (const DiagnosticNote& note : d.notes) {
      out += paint("note", "1;36") + ": " + note.message;
      if (note.span.valid()) out += " (" + FormatLocation(sources, note.span) + ")";
      out += "\n";
    }
    if (!d.witness.empty()) {
      out += paint("note", "1;36") + ": witness: start";
      for (const WitnessStep& step : d.witness) out += " -> " + step.label;
      out += "\n";
    }
    if (d.help) out += paint("help", "1;32") + ": " + *d.help + "\n";
    out += "\n";
  }
  return out;
}

std::string SummaryLine(const std::vector<Diagnostic>& diagnostics) {
  std::size_t counts[3] = {0, 0, 0};
  for (const Diagnostic& d : diagnostics) ++counts[static_cast<int>(d.severity)];
  auto part = [](std::size_t n, std::string_view word) {
    return std::to_string(n) + " " + std::string(word) + (n == 1 ? "" : "s");
  };
  if (counts[0] + counts[1] + counts[2] == 0) return "no findings";
  std::string line = part(counts[2], "error") + ", " + part(counts[1], "warning");
  if (counts[0] > 0) line += ", " + part(counts[0], "note");
  return line;
}

}  // namespace lr
