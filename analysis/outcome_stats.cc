#include "analysis/outcome_stats.h"

#include <cctype>

namespace lr {
namespace {

std::string_view Trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  return text;
}

}  // namespace

OutcomeStats ParseOutcomeStats(const SourceManager& sources, FileId file, DiagnosticSink& sink) {
  OutcomeStats stats;
  const std::string_view text = sources.file(file).text();
  std::uint32_t begin = 0;
  bool first = true;
  while (begin < text.size()) {
    std::uint32_t end = begin;
    while (end < text.size() && text[end] != '\n') ++end;
    const std::string_view raw = text.substr(begin, end - begin);
    const std::string_view line = Trim(raw);
    const Span span{file, begin, end};
    const bool header = first && line == "path,outcome,count";
    first = false;
    if (!line.empty() && line.front() != '#' && !header) {
      std::vector<std::string_view> fields;
      std::string_view rest = line;
      while (true) {
        const auto comma = rest.find(',');
        fields.push_back(Trim(rest.substr(0, comma)));
        if (comma == std::string_view::npos) break;
        rest = rest.substr(comma + 1);
      }
      std::uint64_t count = 0;
      bool ok = fields.size() == 3 && !fields[0].empty() && !fields[1].empty() && !fields[2].empty();
      if (ok) {
        for (char c : fields[2]) {
          if (!std::isdigit(static_cast<unsigned char>(c)) || count > (UINT64_MAX - 9) / 10) {
            ok = false;
            break;
          }
          count = count * 10 + static_cast<std::uint64_t>(c - '0');
        }
      }
      if (ok) {
        auto& counts = stats.by_path[std::string(fields[0])];
        bool merged = false;
        for (OutcomeCount& existing : counts) {
          if (existing.outcome == fields[1]) {
            existing.count += count;
            merged = true;
          }
        }
        if (!merged) counts.push_back({std::string(fields[1]), count, span});
      } else {
        Diagnostic& d = sink.Report(Code::LR504, span,
                                    "an outcome-statistics line is `path,outcome,count` with a "
                                    "count of zero or more");
        d.help = "for example `CollectBlueObjects/look/drive/turn,done,412`";
      }
    }
    begin = end + 1;
  }
  return stats;
}

}  // namespace lr
