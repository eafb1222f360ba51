#include "frontend/diagnostic.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <tuple>

namespace lr {
namespace {

constexpr std::array kCodes = {
#define LR_DIAGNOSTIC(code, severity, summary) \
  CodeInfo{Code::code, #code, Severity::k##severity, summary},
#include "frontend/diagnostic_codes.def"
#undef LR_DIAGNOSTIC
};

}  // namespace

std::string_view SeverityName(Severity severity) {
  switch (severity) {
    case Severity::kNote: return "note";
    case Severity::kWarning: return "warning";
    case Severity::kError: return "error";
  }
  return "error";
}

std::span<const CodeInfo> AllCodes() { return kCodes; }

const CodeInfo& Info(Code code) { return kCodes[static_cast<std::size_t>(code)]; }

std::optional<Code> ParseCode(std::string_view name) {
  for (const CodeInfo& info : kCodes) {
    if (info.name.size() != name.size()) continue;
    bool same = true;
    for (std::size_t i = 0; i < name.size() && same; ++i) {
      same = std::toupper(static_cast<unsigned char>(name[i])) == info.name[i];
    }
    if (same) return info.code;
  }
  return std::nullopt;
}

DiagnosticSink::DiagnosticSink(std::uint32_t error_limit_per_file)
    : error_limit_(error_limit_per_file) {}

Diagnostic& DiagnosticSink::Report(Code code, Span span, std::string message) {
  const Severity severity = Info(code).default_severity;
  if (severity == Severity::kError && span.valid()) {
    if (errors_per_file_.size() <= span.file) errors_per_file_.resize(span.file + 1, 0);
    std::uint32_t& count = errors_per_file_[span.file];
    if (count > error_limit_) {
      discarded_ = Diagnostic{code, severity, {}, span, {}, {}, {}, {}, {}};
      return discarded_;
    }
    if (count == error_limit_) {
      ++count;
      diagnostics_.push_back(Diagnostic{code, severity, std::move(message), span, {}, {}, {}, {}, {}});
      diagnostics_.back().notes.push_back(DiagnosticNote{
          "this file has more than " + std::to_string(error_limit_) +
              " errors; the rest of its errors are not shown",
          Span{}});
      return diagnostics_.back();
    }
    ++count;
  }
  diagnostics_.push_back(Diagnostic{code, severity, std::move(message), span, {}, {}, {}, {}, {}});
  return diagnostics_.back();
}

void DiagnosticSink::Adopt(std::vector<Diagnostic> diagnostics) {
  for (Diagnostic& d : diagnostics) {
    if (d.severity == Severity::kError && d.span.valid()) {
      if (errors_per_file_.size() <= d.span.file) errors_per_file_.resize(d.span.file + 1, 0);
      ++errors_per_file_[d.span.file];
    }
    diagnostics_.push_back(std::move(d));
  }
}

bool DiagnosticSink::Saturated(FileId file) const {
  return file < errors_per_file_.size() && errors_per_file_[file] > error_limit_;
}

std::uint32_t DiagnosticSink::ErrorCount(FileId file) const {
  return file < errors_per_file_.size() ? errors_per_file_[file] : 0;
}

std::size_t DiagnosticSink::ErrorCount() const {
  return static_cast<std::size_t>(std::count_if(
      diagnostics_.begin(), diagnostics_.end(),
      [](const Diagnostic& d) { return d.severity == Severity::kError; }));
}

void SortDiagnostics(std::vector<Diagnostic>& diagnostics, const SourceManager& sources) {
  auto key = [&](const Diagnostic& d) {
    std::string_view path = d.span.valid() ? std::string_view(sources.file(d.span.file).path())
                                           : std::string_view();
    return std::make_tuple(path, d.span.begin, d.span.end, Info(d.code).name,
                           std::string_view(d.message));
  };
  std::stable_sort(diagnostics.begin(), diagnostics.end(),
                   [&](const Diagnostic& a, const Diagnostic& b) { return key(a) < key(b); });
  diagnostics.erase(std::unique(diagnostics.begin(), diagnostics.end(),
                                [&](const Diagnostic& a, const Diagnostic& b) {
                                  return key(a) == key(b);
                                }),
                    diagnostics.end());
}

}  // namespace lr
