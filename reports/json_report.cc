#include "reports/json_report.h"

#include <nlohmann/json.hpp>

#include "reports/location.h"

namespace lr {
namespace {

using Json = nlohmann::ordered_json;

Json LocationJson(const SourceManager& sources, Span span) {
  const Location location = Locate(sources, span);
  if (location.path.empty()) return nullptr;
  return Json{{"file", location.path},
              {"start", {{"line", location.start.line}, {"column", location.start.column}}},
              {"end", {{"line", location.end.line}, {"column", location.end.column}}},
              {"offset", span.begin},
              {"length", span.end - span.begin}};
}

}  // namespace

std::string RenderJson(const std::vector<Diagnostic>& diagnostics, const SourceManager& sources,
                       std::size_t files_checked) {
  Json findings = Json::array();
  std::size_t counts[3] = {0, 0, 0};
  for (const Diagnostic& d : diagnostics) {
    ++counts[static_cast<int>(d.severity)];
    Json finding{{"code", Info(d.code).name},
                 {"severity", SeverityName(d.severity)},
                 {"message", d.message},
                 {"location", LocationJson(sources, d.span)}};
    Json notes = Json::array();
    for (const DiagnosticNote& note : d.notes) {
      notes.push_back(Json{{"message", note.message}, {"location", LocationJson(sources, note.span)}});
    }
    finding["notes"] = std::move(notes);
    finding["help"] = d.help ? Json(*d.help) : Json(nullptr);
    if (d.fix) {
      finding["fix"] = Json{{"location", LocationJson(sources, d.fix->span)},
                            {"replacement", d.fix->replacement}};
    } else {
      finding["fix"] = nullptr;
    }
    Json witness = Json::array();
    for (const WitnessStep& step : d.witness) {
      witness.push_back(Json{{"step", step.label}, {"location", LocationJson(sources, step.span)}});
    }
    finding["witness"] = std::move(witness);
    if (!d.joints.empty()) finding["joints"] = d.joints;
    findings.push_back(std::move(finding));
  }
  Json root{{"tool", {{"name", "lightrocks"}, {"version", LR_VERSION}}},
            {"schema", 1},
            {"findings", std::move(findings)},
            {"summary",
             {{"files", files_checked},
              {"errors", counts[2]},
              {"warnings", counts[1]},
              {"notes", counts[0]}}}};
  // Invalid UTF-8 in messages (quoted from hostile input) is replaced, never thrown on.
  return root.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace lr
