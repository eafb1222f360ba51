// Findings of a snapshot as the protocol's diagnostics: one list per file, with the notes as
// related information, the code linking to its explanation, and the fix as data that a code
// action can turn into an edit without the snapshot.
#include <algorithm>

#include "lsp/features.h"

namespace lr::lsp {
namespace {

int SeverityOf(Severity severity) {
  switch (severity) {
    case Severity::kError: return 1;
    case Severity::kWarning: return 2;
    case Severity::kNote: return 3;
  }
  return 3;
}

// Findings about code that does nothing, which editors draw faded.
bool IsUnnecessary(Code code) {
  return code == Code::LR108 || code == Code::LR308 || code == Code::LR402 || code == Code::LR403;
}

// Witness steps shown as related information; a longer path is cut (the text report has it).
constexpr std::size_t kMaxWitnessSteps = 20;

}  // namespace

std::map<std::string, Json> DiagnosticsByFile(const Snapshot& snapshot, PositionEncoding encoding,
                                              const std::string& docs_url) {
  if (snapshot.run == nullptr) return {};
  return DiagnosticsByFile(snapshot.run->diagnostics, snapshot.run->models.sources, encoding, docs_url);
}

std::map<std::string, Json> DiagnosticsByFile(const std::vector<Diagnostic>& diagnostics,
                                              const SourceManager& sources,
                                              PositionEncoding encoding, const std::string& docs_url) {
  std::map<std::string, Json> by_file;
  std::map<FileId, LineIndex> lines;
  const auto path_of = [&](FileId id) { return SourceOverlays::Key(sources.file(id).path()); };
  const auto range_of = [&](Span span) {
    auto it = lines.find(span.file);
    if (it == lines.end()) it = lines.emplace(span.file, LineIndex(sources.file(span.file).text())).first;
    return it->second.Range(span.begin, span.end, encoding);
  };
  const auto location_of = [&](Span span) {
    return Json{{"uri", UriFromPath(path_of(span.file))}, {"range", range_of(span)}};
  };
  for (const Diagnostic& d : diagnostics) {
    if (!d.span.valid()) continue;
    const std::string path = path_of(d.span.file);
    Json& file = by_file[path];
    if (file.is_null()) file = {{"uri", UriFromPath(path)}, {"diagnostics", Json::array()}};
    const std::string_view code = Info(d.code).name;
    std::string message = d.message;
    Json related = Json::array();
    for (const DiagnosticNote& note : d.notes) {
      if (note.span.valid()) {
        related.push_back({{"location", location_of(note.span)}, {"message", note.message}});
      } else {
        message += "\nnote: " + note.message;
      }
    }
    if (d.help) message += "\nhelp: " + *d.help;
    for (std::size_t i = 0; i < d.witness.size() && i < kMaxWitnessSteps; ++i) {
      if (!d.witness[i].span.valid()) continue;
      related.push_back({{"location", location_of(d.witness[i].span)},
                         {"message", "path step " + std::to_string(i + 1) + ": " + d.witness[i].label}});
    }
    Json diagnostic{{"range", range_of(d.span)},
                    {"severity", SeverityOf(d.severity)},
                    {"code", code},
                    {"source", "lightrocks"},
                    {"message", message}};
    if (!docs_url.empty()) diagnostic["codeDescription"] = {{"href", docs_url + "#" + std::string(code)}};
    if (!related.empty()) diagnostic["relatedInformation"] = std::move(related);
    if (IsUnnecessary(d.code)) diagnostic["tags"] = Json::array({1});
    if (d.fix && d.fix->span.valid()) {
      const std::string title = !d.fix->title.empty()        ? d.fix->title
                                : d.fix->replacement.empty() ? "remove it"
                                                             : "change to `" + d.fix->replacement + "`";
      diagnostic["data"] = {
          {"fixes", Json::array({{{"title", title},
                                  {"edits", Json::array({{{"uri", UriFromPath(path_of(d.fix->span.file))},
                                                          {"range", range_of(d.fix->span)},
                                                          {"newText", d.fix->replacement}}})}}})}};
    }
    file["diagnostics"].push_back(std::move(diagnostic));
  }
  return by_file;
}

}  // namespace lr::lsp
