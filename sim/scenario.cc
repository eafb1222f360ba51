#include "sim/scenario.h"

#include <cctype>

namespace lr {
namespace {

bool IsIdentifier(std::string_view word) {
  if (word.empty() || !(std::isalpha(static_cast<unsigned char>(word[0])) || word[0] == '_')) {
    return false;
  }
  for (char c : word) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  }
  return true;
}

}  // namespace

Scenario ParseScenario(const SourceManager& sources, FileId file, DiagnosticSink& sink) {
  Scenario scenario;
  scenario.file = Span{file, 0, 0};
  const std::string_view text = sources.file(file).text();
  std::uint32_t begin = 0;
  while (begin <= text.size()) {
    std::uint32_t end = begin;
    while (end < text.size() && text[end] != '\n') ++end;
    std::string_view line = text.substr(begin, end - begin);
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    // Words separated by white space; a `:` before the outcome is accepted too.
    struct Word {
      std::string_view text;
      std::uint32_t at;
    };
    std::vector<Word> words;
    for (std::uint32_t i = 0; i < line.size();) {
      while (i < line.size() && (std::isspace(static_cast<unsigned char>(line[i])) || line[i] == ':')) ++i;
      const std::uint32_t start = i;
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i])) && line[i] != ':') ++i;
      if (i > start) words.push_back({line.substr(start, i - start), begin + start});
    }
    if (!words.empty()) {
      const Span span{file, words.front().at,
                      words.back().at + static_cast<std::uint32_t>(words.back().text.size())};
      ScenarioLine parsed;
      parsed.span = span;
      bool ok = words.size() == 2;
      if (ok) {
        std::string_view path = words[0].text;
        while (!path.empty()) {
          const auto slash = path.find('/');
          const std::string_view part = path.substr(0, slash);
          if (!IsIdentifier(part)) ok = false;
          parsed.path.emplace_back(part);
          if (slash == std::string_view::npos) break;
          path = path.substr(slash + 1);
          if (path.empty()) ok = false;
        }
        ok = ok && IsIdentifier(words[1].text);
        parsed.outcome = std::string(words[1].text);
        parsed.outcome_span = Span{file, words[1].at,
                                   words[1].at + static_cast<std::uint32_t>(words[1].text.size())};
      }
      if (ok) {
        scenario.lines.push_back(std::move(parsed));
      } else {
        Diagnostic& d = sink.Report(Code::LR614, span,
                                    "a scenario line is `PATH OUTCOME`, e.g. `first/pick/grasp "
                                    "grasped`");
        d.help = "name the action instance by its path from the simulated model, then the outcome";
      }
    }
    if (end >= text.size()) break;
    begin = end + 1;
  }
  return scenario;
}

}  // namespace lr
