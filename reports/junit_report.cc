#include "reports/junit_report.h"

#include <map>

#include "reports/fingerprint.h"
#include "reports/location.h"

namespace lr {
namespace {

std::string Escape(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 forbids most control characters; they are dropped.
        if (c < 0x20 && c != '\n' && c != '\t' && c != '\r') break;
        out += static_cast<char>(c);
    }
  }
  return out;
}

}  // namespace

std::string RenderJunit(const std::vector<Diagnostic>& diagnostics, const ModelSet& models) {
  std::map<FileId, std::vector<const Diagnostic*>> by_file;
  std::vector<const Diagnostic*> unplaced;
  for (const Diagnostic& d : diagnostics) {
    if (d.span.valid()) by_file[d.span.file].push_back(&d);
    else unplaced.push_back(&d);
  }
  std::size_t tests = 0;
  std::size_t failures = 0;
  std::string suites;
  for (const LoadedFile& file : models.files) {
    if (!file.requested) continue;
    const auto& found = by_file[file.id];
    std::size_t file_failures = 0;
    std::string failures_xml;
    std::string output;
    for (const Diagnostic* d : found) {
      const std::string location = FormatLocation(models.sources, d->span);
      if (d->severity == Severity::kError) {
        ++file_failures;
        failures_xml += "      <failure type=\"" + std::string(Info(d->code).name) +
                        "\" message=\"" + Escape(d->message) + "\">" + Escape(location) + ": " +
                        Escape(d->message) + (d->help ? "\nhelp: " + Escape(*d->help) : "") +
                        "</failure>\n";
      } else {
        output += location + ": " + std::string(SeverityName(d->severity)) + "[" +
                  std::string(Info(d->code).name) + "]: " + d->message + "\n";
      }
    }
    const ast::Identifier* name = file.ast->model_name();
    const std::string model = name && !name->name.empty() ? name->name : file.display_path;
    const std::string package = file.ast->package ? file.ast->package->ToString() : "";
    ++tests;
    failures += file_failures ? 1 : 0;
    suites += "  <testsuite name=\"" + Escape(file.display_path) + "\" tests=\"1\" failures=\"" +
              std::to_string(file_failures ? 1 : 0) + "\" errors=\"0\" skipped=\"0\">\n";
    suites += "    <testcase classname=\"" + Escape(package.empty() ? model : package + "." + model) +
              "\" name=\"" + Escape(model) + "\" file=\"" + Escape(ArtifactUri(file.display_path)) +
              "\">\n" + failures_xml;
    if (!output.empty()) suites += "      <system-out>" + Escape(output) + "</system-out>\n";
    suites += "    </testcase>\n  </testsuite>\n";
  }
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"lightrocks\" tests=\"" +
                    std::to_string(tests) + "\" failures=\"" + std::to_string(failures) + "\">\n";
  xml += suites;
  xml += "</testsuites>\n";
  return xml;
}

}  // namespace lr
