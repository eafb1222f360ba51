#include "reports/sarif_report.h"

#include <nlohmann/json.hpp>

#include "reports/fingerprint.h"
#include "reports/location.h"

namespace lr {
namespace {

using Json = nlohmann::ordered_json;

std::string_view Level(Severity severity) {
  switch (severity) {
    case Severity::kError: return "error";
    case Severity::kWarning: return "warning";
    case Severity::kNote: return "note";
  }
  return "error";
}

Json PhysicalLocation(const SourceManager& sources, Span span) {
  const Location location = Locate(sources, span);
  Json region{{"startLine", location.start.line}, {"startColumn", location.start.column}};
  region["endLine"] = location.end.line;
  // SARIF regions are non-empty by convention; a zero-width span marks one column.
  region["endColumn"] = location.end.line == location.start.line &&
                                location.end.column <= location.start.column
                            ? location.start.column + 1
                            : location.end.column;
  return Json{{"artifactLocation", {{"uri", ArtifactUri(location.path)}}}, {"region", region}};
}

// A region exactly as the span (an empty one is an insertion point), with its bytes.
Json ExactRegion(const Location& location, Span span) {
  return Json{{"startLine", location.start.line}, {"startColumn", location.start.column},
              {"endLine", location.end.line},     {"endColumn", location.end.column},
              {"byteOffset", span.begin},         {"byteLength", span.end - span.begin}};
}

// SARIF `fixes`: the finding's fix as one replacement in one artifact.
Json Fixes(const SourceManager& sources, const Fix& fix) {
  const Location location = Locate(sources, fix.span);
  Json replacement{{"deletedRegion", ExactRegion(location, fix.span)},
                   {"insertedContent", {{"text", fix.replacement}}}};
  Json change{{"artifactLocation", {{"uri", ArtifactUri(location.path)}}},
              {"replacements", Json::array({std::move(replacement)})}};
  return Json::array({Json{{"description", {{"text", fix.title}}},
                           {"artifactChanges", Json::array({std::move(change)})}}});
}

// The first paragraph after the title: the rule's full description.
std::string FirstParagraph(std::string_view markdown) {
  const auto title_end = markdown.find('\n');
  if (title_end == std::string_view::npos) return std::string(markdown);
  std::string_view rest = markdown.substr(title_end + 1);
  while (!rest.empty() && rest.front() == '\n') rest.remove_prefix(1);
  const auto end = rest.find("\n\n");
  return std::string(rest.substr(0, end));
}

}  // namespace

std::string RenderSarif(const std::vector<Diagnostic>& diagnostics, const SourceManager& sources,
                        std::span<const RuleHelp> help) {
  Json rules = Json::array();
  for (const CodeInfo& info : AllCodes()) {
    std::string_view markdown;
    for (const RuleHelp& h : help) {
      if (h.code == info.name) markdown = h.markdown;
    }
    const std::string summary(info.summary);
    Json rule{{"id", info.name},
              {"name", info.name},
              {"shortDescription", {{"text", summary}}},
              {"fullDescription", {{"text", markdown.empty() ? summary : FirstParagraph(markdown)}}},
              {"defaultConfiguration", {{"level", Level(info.default_severity)}}},
              {"help",
               {{"text", markdown.empty() ? summary : std::string(markdown)},
                {"markdown", markdown.empty() ? summary : std::string(markdown)}}}};
    rules.push_back(std::move(rule));
  }
  Json results = Json::array();
  for (const Diagnostic& d : diagnostics) {
    std::string text = d.message;
    if (d.help) text += "\nhelp: " + *d.help;
    Json result{{"ruleId", Info(d.code).name},
                {"ruleIndex", static_cast<int>(d.code)},
                {"level", Level(d.severity)},
                {"message", {{"text", text}}}};
    Json locations = Json::array();
    if (d.span.valid()) locations.push_back(Json{{"physicalLocation", PhysicalLocation(sources, d.span)}});
    result["locations"] = std::move(locations);
    Json related = Json::array();
    int id = 1;
    for (const DiagnosticNote& note : d.notes) {
      if (!note.span.valid()) continue;
      related.push_back(Json{{"id", id++},
                             {"physicalLocation", PhysicalLocation(sources, note.span)},
                             {"message", {{"text", note.message}}}});
    }
    if (!related.empty()) result["relatedLocations"] = std::move(related);
    if (!d.witness.empty()) {
      Json steps = Json::array();
      for (const WitnessStep& step : d.witness) {
        Json location{{"message", {{"text", step.label}}}};
        if (step.span.valid()) location["physicalLocation"] = PhysicalLocation(sources, step.span);
        steps.push_back(Json{{"location", std::move(location)}});
      }
      result["codeFlows"] = Json::array(
          {Json{{"message", {{"text", "witness: the path from `start` that shows the finding"}}},
                {"threadFlows", Json::array({Json{{"locations", std::move(steps)}}})}}});
    }
    if (d.fix && d.fix->span.valid()) result["fixes"] = Fixes(sources, *d.fix);
    result["partialFingerprints"] = Json{{"lightrocks/v1", Fingerprint(d, sources)}};
    if (!d.joints.empty()) result["properties"] = Json{{"joints", d.joints}};
    results.push_back(std::move(result));
  }
  Json root{{"$schema", "https://json.schemastore.org/sarif-2.1.0.json"},
            {"version", "2.1.0"},
            {"runs",
             Json::array({Json{{"tool",
                                {{"driver",
                                  {{"name", "lightrocks"},
                                   {"version", LR_VERSION},
                                   {"rules", std::move(rules)}}}}},
                               {"columnKind", "unicodeCodePoints"},
                               {"results", std::move(results)}}})}};
  return root.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace lr
