#pragma once
/// Renderers of a diff (pipeline/diff.h, `lightrocks diff`): text for a terminal, Markdown for a
/// pull-request comment (a summary table, then the details folded in `<details>`), SARIF 2.1.0
/// with each result's `baselineState`, JSON (docs/diff-format.md, docs/diff-schema.json) and
/// GitLab's code-quality report of the findings the change adds.

#include <span>
#include <string>
#include <string_view>

#include "pipeline/diff.h"
#include "reports/sarif_report.h"
#include "reports/text_report.h"

namespace lr {

std::string_view Spelling(FindingState state);        // "new", "updated", "absent", "unchanged"
std::string_view Spelling(FileChangeKind kind);       // "added", "removed", "modified", "renamed"
std::string_view Spelling(ModelChangeKind kind);      // "added", "removed", "modified", "renamed"
std::string_view Spelling(KinematicVerdict verdict);  // "not checked", "ok", "unreachable", …
std::string_view Spelling(ProbabilityChange::Gate gate);  // the lightrocks.toml key, or ""

std::string RenderDiffText(const DiffResult& diff, const TextReportOptions& options = {});
std::string RenderDiffMarkdown(const DiffResult& diff);
/// The findings of HEAD (`new`, `updated`, `unchanged`) and those the change fixed (`absent`,
/// with `kind` `pass`: nothing is wrong there any more), each with the diff's fingerprint.
std::string RenderDiffSarif(const DiffResult& diff, std::span<const RuleHelp> help);
std::string RenderDiffJson(const DiffResult& diff);
/// The new and updated findings in GitLab's code-quality format.
std::string RenderDiffCodeQuality(const DiffResult& diff);

/// One line: "passes" or "fails: 1 new error, 1 gate crossed".
std::string DiffVerdictLine(const DiffResult& diff);

}  // namespace lr
