#pragma once
/// The one representation of a finding. Every phase emits `Diagnostic`s into a `DiagnosticSink`;
/// only `reports/` renders them.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "frontend/source.h"

namespace lr {

enum class Severity : std::uint8_t { kNote, kWarning, kError };
std::string_view SeverityName(Severity severity);  // "note", "warning", "error"

enum class Code : std::uint16_t {
#define LR_DIAGNOSTIC(code, severity, summary) code,
#include "frontend/diagnostic_codes.def"
#undef LR_DIAGNOSTIC
};

struct CodeInfo {
  Code code;
  std::string_view name;  // "LR404"
  Severity default_severity;
  std::string_view summary;
};

/// All codes in registry order.
std::span<const CodeInfo> AllCodes();
const CodeInfo& Info(Code code);
/// Looks up "LR404" (case-insensitive); nullopt if no such code.
std::optional<Code> ParseCode(std::string_view name);

struct DiagnosticNote {
  std::string message;
  Span span;  // may be invalid: a note without a location
};

/// The edit a finding's `help` proposes, machine-applicable: replace the bytes of `span` by
/// `replacement` (an empty span inserts, an empty replacement deletes). Applied alone, it
/// removes the finding and adds no error. `title` names it for an editor's code action
/// ("replace `Nmm` with `Nm`", "add `import common.Grip;`"). docs/decisions.md, Fixes, lists the
/// codes that carry one.
struct Fix {
  Span span;
  std::string replacement;
  std::string title;
};

/// One step of a witness path (`node:outcome`), with the span of the transition or node.
struct WitnessStep {
  std::string label;
  Span span;
};

struct Diagnostic {
  Code code;
  Severity severity;
  std::string message;
  Span span;
  std::vector<DiagnosticNote> notes;
  std::optional<std::string> help;
  std::optional<Fix> fix;
  std::vector<WitnessStep> witness;
  /// The robot configuration a kinematic finding is about (rad, m for prismatic joints, in the
  /// order of the robot's moving joints, full precision), for JSON and SARIF; empty otherwise.
  std::vector<double> joints;
};

/// Collects findings. Phases never stop at the first error; the sink counts errors per file so
/// that a file of garbage cannot flood a run (`error_limit` errors, then one note).
class DiagnosticSink {
 public:
  explicit DiagnosticSink(std::uint32_t error_limit_per_file = 100);

  /// Records a diagnostic with the code's default severity; returns it for notes and help.
  Diagnostic& Report(Code code, Span span, std::string message);
  /// True when `file` reached the error limit: callers may stop emitting syntax errors for it.
  bool Saturated(FileId file) const;
  /// Takes over findings collected by another sink (e.g. one per parallel worker).
  void Adopt(std::vector<Diagnostic> diagnostics);
  std::uint32_t error_limit() const { return error_limit_; }

  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  std::vector<Diagnostic> Take() { return std::move(diagnostics_); }
  std::size_t ErrorCount() const;
  /// Errors reported so far in `file` (later phases stay silent about a model with errors).
  std::uint32_t ErrorCount(FileId file) const;

 private:
  std::uint32_t error_limit_;
  std::vector<Diagnostic> diagnostics_;
  std::vector<std::uint32_t> errors_per_file_;
  Diagnostic discarded_;  // target of reports past the limit
};

/// Sorts findings by file path, position, code and message, so that output is byte-for-byte
/// deterministic whatever order the phases ran in. Removes exact duplicates.
void SortDiagnostics(std::vector<Diagnostic>& diagnostics, const SourceManager& sources);

}  // namespace lr
