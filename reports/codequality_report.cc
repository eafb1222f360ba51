#include "reports/codequality_report.h"

#include <nlohmann/json.hpp>

#include "reports/fingerprint.h"
#include "reports/location.h"

namespace lr {
namespace {

std::string_view CodeQualitySeverity(Severity severity) {
  switch (severity) {
    case Severity::kError:
      return "critical";
    case Severity::kWarning:
      return "minor";
    case Severity::kNote:
      return "info";
  }
  return "critical";
}

}  // namespace

std::string RenderCodeQuality(const std::vector<Diagnostic>& diagnostics,
                              const SourceManager& sources,
                              const std::vector<std::string>& fingerprints) {
  using Json = nlohmann::ordered_json;
  Json issues = Json::array();
  for (std::size_t i = 0; i < diagnostics.size(); ++i) {
    const Diagnostic& d = diagnostics[i];
    const Location location = Locate(sources, d.span);
    std::string description = d.message;
    if (d.help) description += " (help: " + *d.help + ")";
    // A finding without a place (a run-wide one) is shown at the top of the repository.
    Json where{{"path", location.path.empty() ? std::string(".") : ArtifactUri(location.path)},
               {"lines", {{"begin", location.path.empty() ? 1 : location.start.line}}}};
    issues.push_back(
        Json{{"description", description},
             {"check_name", Info(d.code).name},
             {"fingerprint", i < fingerprints.size() ? fingerprints[i] : Fingerprint(d, sources)},
             {"severity", CodeQualitySeverity(d.severity)},
             {"location", std::move(where)}});
  }
  return issues.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace lr
