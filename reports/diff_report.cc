#include "reports/diff_report.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "reports/codequality_report.h"
#include "reports/json_report.h"
#include "reports/location.h"
#include "reports/number_format.h"

namespace lr {
namespace {

using Json = nlohmann::ordered_json;

std::string Count(std::size_t n, std::string_view word) {
  return std::to_string(n) + " " + std::string(word) + (n == 1 ? "" : "s");
}

std::string Ticked(std::string_view name) { return "`" + std::string(name) + "`"; }

std::string VersionName(const DiffVersion& version) {
  if (!version.revision) return version.spec;
  return version.spec + " (" + version.commit.substr(0, 12) + ")";
}

std::vector<Diagnostic> FindingsIn(const DiffResult& diff, FindingState state) {
  std::vector<Diagnostic> out;
  for (const FindingChange& f : diff.findings) {
    if (f.state == state) out.push_back(f.finding);
  }
  return out;
}

std::string FindingsLine(const DiffResult& diff) {
  auto with_errors = [&](FindingState state) {
    const std::size_t n = diff.Count(state);
    const std::size_t errors = diff.Count(state, Severity::kError);
    return std::to_string(n) + " " + std::string(Spelling(state)) +
           (errors > 0 ? " (" + Count(errors, "error") + ")" : "");
  };
  return "findings: " + with_errors(FindingState::kNew) + ", " +
         with_errors(FindingState::kUpdated) + ", " +
         std::to_string(diff.Count(FindingState::kAbsent)) + " fixed, " +
         std::to_string(diff.Count(FindingState::kUnchanged)) + " unchanged";
}

// A finding in one line: `path:line:col: severity[code]: message`.
std::string OneLine(const Diagnostic& d, const SourceManager& sources) {
  const std::string location = FormatLocation(sources, d.span);
  return (location.empty() ? "" : location + ": ") + std::string(SeverityName(d.severity)) + "[" +
         std::string(Info(d.code).name) + "]: " + d.message;
}

std::string ModelLine(const ModelChange& m) {
  std::string line = std::string(Spelling(m.kind)) + " " +
                     std::string(ast::Spelling(m.model_kind)) + " " + Ticked(m.name);
  if (!m.previous_name.empty()) line += " (was " + Ticked(m.previous_name) + ")";
  return line + " in " + m.path;
}

std::string FileLine(const FileChange& f) {
  switch (f.kind) {
    case FileChangeKind::kAdded:
      return "added " + f.head_path;
    case FileChangeKind::kRemoved:
      return "removed " + f.base_path;
    case FileChangeKind::kModified:
      return "modified " + f.head_path;
    case FileChangeKind::kRenamed:
      return "renamed " + f.base_path + " -> " + f.head_path +
             (f.text_changed ? " (and edited)" : "");
  }
  return "";
}

std::string ReachedLine(const ReachedModel& r) {
  std::string line = std::string(ast::Spelling(r.kind)) + " " + Ticked(r.name);
  if (r.top_level) line += " (top level)";
  if (!r.through.empty()) {
    line += " through ";
    constexpr std::size_t kShown = 3;
    for (std::size_t i = 0; i < r.through.size() && i < kShown; ++i) {
      line += (i ? ", " : "") + Ticked(r.through[i]);
    }
    if (r.through.size() > kShown)
      line += " and " + std::to_string(r.through.size() - kShown) + " more";
  }
  return line;
}

std::string Subject(ast::ModelKind kind, const std::string& model) {
  return std::string(ast::Spelling(kind)) + " " + Ticked(model);
}

std::string ReachabilityLine(const ReachabilityChange& r) {
  const std::string what =
      r.subject == ReachabilityChange::Subject::kOutcome
          ? "outcome " + Ticked(r.name) +
                (r.reachable ? " can now be reached" : " can no longer be reached")
          : "node " + Ticked(r.name) + (r.reachable ? " became reachable" : " became unreachable");
  return Subject(r.model_kind, r.model) + ": " + what;
}

std::string GateText(const ProbabilityChange& p) {
  if (p.crossed == ProbabilityChange::Gate::kNone) return "";
  std::string limit;
  switch (p.crossed) {
    case ProbabilityChange::Gate::kSuccessDrop:
      limit = FormatNumber(p.limit);
      break;
    case ProbabilityChange::Gate::kTimeGrowth:
      limit = FormatNumber(p.limit * 100, "%.4g") + " %";
      break;
    case ProbabilityChange::Gate::kTimeIncrease:
      limit = FormatNumber(p.limit, "%.4g") + " s";
      break;
    case ProbabilityChange::Gate::kNone:
      break;
  }
  return "; crosses `" + std::string(Spelling(p.crossed)) + " = " + limit + "`";
}

std::string ProbabilityLine(const ProbabilityChange& p) {
  const bool time = p.quantity == ProbabilityChange::Quantity::kExpectedTime;
  const char* format = time ? "%.4g" : "%.6g";
  const std::string unit = time ? " s" : "";
  std::string what;
  switch (p.quantity) {
    case ProbabilityChange::Quantity::kSuccessProbability:
      what = "success probability";
      break;
    case ProbabilityChange::Quantity::kOutcomeProbability:
      what = "probability of " + Ticked(p.outcome);
      break;
    case ProbabilityChange::Quantity::kExpectedTime:
      what = "expected cycle time";
      break;
  }
  auto value = [&](double v) { return FormatNumber(v, format) + (std::isinf(v) ? "" : unit); };
  std::string line = Subject(p.model_kind, p.model) + ": " + what + " " + value(p.before) + " -> " +
                     value(p.after);
  if (std::isfinite(p.before) && std::isfinite(p.after)) {
    line += " (" + FormatNumber(p.absolute(), time ? "%+.4g" : "%+.6g") + unit;
    if (const auto relative = p.relative()) line += ", " + FormatNumber(*relative * 100, "%+.1f") + " %";
    line += ")";
  }
  return line + GateText(p);
}

std::string CodeLine(const GeneratedCodeChange& c) {
  return Subject(c.model_kind, c.model) + ": generated C++ changed (" +
         std::to_string(c.lines_before) + " -> " + std::to_string(c.lines_after) + " lines)";
}

std::string PoseLine(const PoseChange& p) {
  return "taught pose " + Ticked(p.pose) + ": " + std::string(Spelling(p.before)) + " -> " +
         std::string(Spelling(p.after));
}

std::string MotionLine(const MotionChange& m) {
  return "motion " + Ticked(m.where) + " " + m.from + " -> " + m.to + ": " +
         std::string(Spelling(m.before)) + " -> " + std::string(Spelling(m.after));
}

// Every semantic change as one line, in the order the reports list them.
std::vector<std::string> SemanticLines(const DiffResult& diff) {
  std::vector<std::string> lines;
  for (const ReachabilityChange& r : diff.reachability) lines.push_back(ReachabilityLine(r));
  for (const ProbabilityChange& p : diff.probabilities) lines.push_back(ProbabilityLine(p));
  for (const GeneratedCodeChange& c : diff.generated_code) lines.push_back(CodeLine(c));
  for (const PoseChange& p : diff.poses) lines.push_back(PoseLine(p));
  for (const MotionChange& m : diff.motions) lines.push_back(MotionLine(m));
  return lines;
}

}  // namespace

std::string_view Spelling(FindingState state) {
  switch (state) {
    case FindingState::kNew:
      return "new";
    case FindingState::kUpdated:
      return "updated";
    case FindingState::kAbsent:
      return "absent";
    case FindingState::kUnchanged:
      return "unchanged";
  }
  return "new";
}

std::string_view Spelling(FileChangeKind kind) {
  switch (kind) {
    case FileChangeKind::kAdded:
      return "added";
    case FileChangeKind::kRemoved:
      return "removed";
    case FileChangeKind::kModified:
      return "modified";
    case FileChangeKind::kRenamed:
      return "renamed";
  }
  return "modified";
}

std::string_view Spelling(ModelChangeKind kind) {
  switch (kind) {
    case ModelChangeKind::kAdded:
      return "added";
    case ModelChangeKind::kRemoved:
      return "removed";
    case ModelChangeKind::kModified:
      return "modified";
    case ModelChangeKind::kRenamed:
      return "renamed";
  }
  return "modified";
}

std::string_view Spelling(KinematicVerdict verdict) {
  switch (verdict) {
    case KinematicVerdict::kNotChecked:
      return "not checked";
    case KinematicVerdict::kOk:
      return "ok";
    case KinematicVerdict::kWarning:
      return "warning";
    case KinematicVerdict::kUnreachable:
      return "unreachable";
    case KinematicVerdict::kCollides:
      return "collides";
    case KinematicVerdict::kDetourFound:
      return "collides (detour found)";
    case KinematicVerdict::kNoPath:
      return "no path";
    case KinematicVerdict::kSingular:
      return "singular or out of the workspace";
    case KinematicVerdict::kStopped:
      return "stopped early";
    case KinematicVerdict::kUnverified:
      return "not verifiable";
  }
  return "not checked";
}

std::string_view Spelling(ProbabilityChange::Gate gate) {
  switch (gate) {
    case ProbabilityChange::Gate::kNone:
      return "";
    case ProbabilityChange::Gate::kSuccessDrop:
      return "max_success_probability_drop";
    case ProbabilityChange::Gate::kTimeGrowth:
      return "max_cycle_time_growth";
    case ProbabilityChange::Gate::kTimeIncrease:
      return "max_cycle_time_increase";
  }
  return "";
}

std::string DiffVerdictLine(const DiffResult& diff) {
  if (!diff.failed()) return "passes";
  std::vector<std::string> why;
  const std::size_t errors = diff.Count(FindingState::kNew, Severity::kError);
  const std::size_t warnings = diff.Count(FindingState::kNew, Severity::kWarning);
  if (errors > 0) why.push_back(std::to_string(errors) + " new error" + (errors == 1 ? "" : "s"));
  if (diff.werror && warnings > 0) {
    why.push_back(std::to_string(warnings) + " new warning" + (warnings == 1 ? "" : "s"));
  }
  if (diff.CrossedGates() > 0) why.push_back(Count(diff.CrossedGates(), "gate") + " crossed");
  std::string line = "fails: ";
  for (std::size_t i = 0; i < why.size(); ++i) line += (i ? ", " : "") + why[i];
  return line;
}

std::string RenderDiffText(const DiffResult& diff, const TextReportOptions& options) {
  std::string out = "diff " + VersionName(diff.base) + " -> " + VersionName(diff.head) + "\n";
  out += Count(diff.files.size(), "file") + " changed, " + Count(diff.models.size(), "model") +
         " changed, " + Count(diff.reached.size(), "model") + " reached\n";
  out += FindingsLine(diff) + "\n";
  if (diff.kinematic) {
    // What the workcell's verification cost: HEAD's roots the change does not reach are BASE's.
    const DiffResult::KinematicRoots& roots = diff.kinematic_roots;
    out += "verified in " + diff.workcell + ": " + Count(roots.base_simulated, "root") +
           " simulated in BASE, " + std::to_string(roots.head_simulated) + " in HEAD (" +
           std::to_string(roots.head_reused) + " taken from BASE)\n";
  }
  auto section = [&](std::string_view title, const std::vector<std::string>& lines) {
    if (lines.empty()) return;
    out += "\n" + std::string(title) + ":\n";
    for (const std::string& line : lines) out += "  " + line + "\n";
  };
  std::vector<std::string> lines;
  for (const FileChange& f : diff.files) lines.push_back(FileLine(f));
  section("files", lines);
  lines.clear();
  for (const ModelChange& m : diff.models) lines.push_back(ModelLine(m));
  section("models", lines);
  lines.clear();
  for (const ReachedModel& r : diff.reached) lines.push_back(ReachedLine(r));
  section("reached by the change", lines);
  section("semantic changes", SemanticLines(diff));
  const std::vector<Diagnostic> added = FindingsIn(diff, FindingState::kNew);
  if (!added.empty()) out += "\nnew findings:\n" + RenderText(added, diff.sources, options);
  const std::vector<Diagnostic> updated = FindingsIn(diff, FindingState::kUpdated);
  if (!updated.empty()) out += "\nupdated findings:\n" + RenderText(updated, diff.sources, options);
  lines.clear();
  for (const FindingChange& f : diff.findings) {
    if (f.state == FindingState::kAbsent) lines.push_back(OneLine(f.finding, diff.sources));
  }
  section("fixed findings", lines);
  out += "\ndiff " + DiffVerdictLine(diff) + "\n";
  return out;
}

namespace {

// `lines` folded under `summary (count)`; `count` is the number of lines unless given.
std::string Details(std::string_view summary, const std::vector<std::string>& lines,
                    bool code_block = false, std::size_t count = 0) {
  if (lines.empty()) return "";
  std::string out = "<details><summary>" + std::string(summary) + " (" +
                    std::to_string(count > 0 ? count : lines.size()) + ")</summary>\n\n";
  if (code_block) out += "```text\n";
  for (const std::string& line : lines) out += (code_block ? "" : "- ") + line + "\n";
  if (code_block) out += "```\n";
  return out + "\n</details>\n\n";
}

// Backticks of a finding's text stay code in a fenced block; a fence in it would end the block.
std::string Fenced(std::string text) {
  for (std::size_t at = text.find("```"); at != std::string::npos; at = text.find("```", at)) {
    text.replace(at, 3, "'''");
  }
  return text;
}

}  // namespace

std::string RenderDiffMarkdown(const DiffResult& diff) {
  std::string out =
      "## lightrocks diff `" + VersionName(diff.base) + "` → `" + VersionName(diff.head) + "`\n\n";
  out += std::string(diff.failed() ? "**❌ The change fails the gate**"
                                   : "**✅ The change passes the gate**") +
         " (" + DiffVerdictLine(diff) + ")\n\n";
  const std::vector<std::string> semantic = SemanticLines(diff);
  auto row = [](std::string_view what, const std::string& value) {
    return "| " + std::string(what) + " | " + value + " |\n";
  };
  auto with_errors = [&](FindingState state) {
    const std::size_t errors = diff.Count(state, Severity::kError);
    return std::to_string(diff.Count(state)) +
           (errors > 0 ? " (" + Count(errors, "error") + ")" : "");
  };
  out += "| | |\n|---|---:|\n";
  out += row("files changed", std::to_string(diff.files.size()));
  out += row("models changed", std::to_string(diff.models.size()));
  out += row("models reached by the change", std::to_string(diff.reached.size()));
  out += row("new findings", with_errors(FindingState::kNew));
  out += row("updated findings", with_errors(FindingState::kUpdated));
  out += row("fixed findings", std::to_string(diff.Count(FindingState::kAbsent)));
  out += row("unchanged findings", std::to_string(diff.Count(FindingState::kUnchanged)));
  out += row("semantic changes", std::to_string(semantic.size()));
  out += row("gates crossed", std::to_string(diff.CrossedGates()));
  out += "\n";
  const std::vector<Diagnostic> added = FindingsIn(diff, FindingState::kNew);
  // The findings as `check` prints them, without the blank line after the last.
  auto block = [&](const std::vector<Diagnostic>& findings) {
    std::string text = Fenced(RenderText(findings, diff.sources));
    while (text.size() > 1 && text.ends_with("\n\n")) text.pop_back();
    if (text.ends_with("\n")) text.pop_back();
    return std::vector<std::string>{text};
  };
  if (!added.empty()) out += Details("New findings", block(added), true, added.size());
  const std::vector<Diagnostic> updated = FindingsIn(diff, FindingState::kUpdated);
  if (!updated.empty()) out += Details("Updated findings", block(updated), true, updated.size());
  std::vector<std::string> lines;
  for (const FindingChange& f : diff.findings) {
    if (f.state == FindingState::kAbsent) lines.push_back(Fenced(OneLine(f.finding, diff.sources)));
  }
  out += Details("Fixed findings", lines, true);
  out += Details("Semantic changes", semantic);
  lines.clear();
  for (const ReachedModel& r : diff.reached) lines.push_back(ReachedLine(r));
  out += Details("Models reached by the change", lines);
  lines.clear();
  for (const ModelChange& m : diff.models) lines.push_back(ModelLine(m));
  out += Details("Models changed", lines);
  lines.clear();
  for (const FileChange& f : diff.files) lines.push_back(FileLine(f));
  out += Details("Files changed", lines);
  return out;
}

std::string RenderDiffSarif(const DiffResult& diff, std::span<const RuleHelp> help) {
  std::vector<Diagnostic> findings;
  for (const FindingChange& f : diff.findings) findings.push_back(f.finding);
  Json sarif = Json::parse(RenderSarif(findings, diff.sources, help));
  Json& results = sarif["runs"][0]["results"];
  for (std::size_t i = 0; i < diff.findings.size() && i < results.size(); ++i) {
    const FindingChange& f = diff.findings[i];
    Json& result = results[i];
    result["baselineState"] = Spelling(f.state);
    result["partialFingerprints"] = Json{{"lightrocks/v1", f.fingerprint}};
    if (f.state == FindingState::kAbsent) {
      // Fixed by the change: a pass at the place where BASE had the finding.
      result["kind"] = "pass";
      result["level"] = "none";
    }
  }
  sarif["runs"][0]["properties"] = Json{{"lightrocksDiff",
                                         {{"base", diff.base.spec},
                                          {"head", diff.head.spec},
                                          {"failed", diff.failed()},
                                          {"gatesCrossed", diff.CrossedGates()},
                                          {"semanticChanges", SemanticLines(diff)}}}};
  return sarif.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

namespace {

Json VersionJson(const DiffVersion& v) {
  return Json{{"spec", v.spec},
              {"revision", v.revision},
              {"commit", v.revision ? Json(v.commit) : Json(nullptr)},
              {"files", v.files},
              {"errors", v.errors},
              {"warnings", v.warnings},
              {"notes", v.notes}};
}

Json Finite(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

std::string_view QuantityName(ProbabilityChange::Quantity q) {
  switch (q) {
    case ProbabilityChange::Quantity::kSuccessProbability:
      return "success_probability";
    case ProbabilityChange::Quantity::kOutcomeProbability:
      return "outcome_probability";
    case ProbabilityChange::Quantity::kExpectedTime:
      return "expected_time";
  }
  return "success_probability";
}

// The findings as `check --format json` writes them, one array per group of diagnostics.
Json FindingsJson(const std::vector<Diagnostic>& findings, const SourceManager& sources) {
  return Json::parse(RenderJson(findings, sources, 0))["findings"];
}

}  // namespace

std::string RenderDiffJson(const DiffResult& diff) {
  std::vector<Diagnostic> findings, before;
  for (const FindingChange& f : diff.findings) {
    findings.push_back(f.finding);
    if (f.before) before.push_back(*f.before);
  }
  Json rendered = FindingsJson(findings, diff.sources);
  Json rendered_before = FindingsJson(before, diff.sources);
  Json out_findings = Json::array();
  std::size_t next_before = 0;
  for (std::size_t i = 0; i < diff.findings.size(); ++i) {
    Json finding{{"state", Spelling(diff.findings[i].state)},
                 {"fingerprint", diff.findings[i].fingerprint}};
    for (auto& [key, value] : rendered[i].items()) finding[key] = value;
    finding["before"] = diff.findings[i].before ? rendered_before[next_before++] : Json(nullptr);
    out_findings.push_back(std::move(finding));
  }
  Json files = Json::array();
  for (const FileChange& f : diff.files) {
    files.push_back(Json{{"change", Spelling(f.kind)},
                         {"base", f.base_path.empty() ? Json(nullptr) : Json(f.base_path)},
                         {"head", f.head_path.empty() ? Json(nullptr) : Json(f.head_path)},
                         {"text_changed", f.text_changed}});
  }
  Json models = Json::array();
  for (const ModelChange& m : diff.models) {
    models.push_back(
        Json{{"change", Spelling(m.kind)},
             {"kind", ast::Spelling(m.model_kind)},
             {"name", m.name},
             {"previous_name", m.previous_name.empty() ? Json(nullptr) : Json(m.previous_name)},
             {"path", m.path}});
  }
  Json reached = Json::array();
  for (const ReachedModel& r : diff.reached) {
    reached.push_back(Json{{"kind", ast::Spelling(r.kind)},
                           {"name", r.name},
                           {"top_level", r.top_level},
                           {"through", r.through}});
  }
  Json reachability = Json::array();
  for (const ReachabilityChange& r : diff.reachability) {
    reachability.push_back(
        Json{{"model", r.model},
             {"kind", ast::Spelling(r.model_kind)},
             {"subject", r.subject == ReachabilityChange::Subject::kOutcome ? "outcome" : "node"},
             {"name", r.name},
             {"reachable", r.reachable}});
  }
  Json probabilities = Json::array();
  for (const ProbabilityChange& p : diff.probabilities) {
    const auto relative = p.relative();
    Json gate = p.crossed == ProbabilityChange::Gate::kNone
                    ? Json(nullptr)
                    : Json{{"name", Spelling(p.crossed)}, {"limit", p.limit}};
    probabilities.push_back(Json{{"model", p.model},
                                 {"kind", ast::Spelling(p.model_kind)},
                                 {"quantity", QuantityName(p.quantity)},
                                 {"outcome", p.outcome.empty() ? Json(nullptr) : Json(p.outcome)},
                                 {"before", Finite(p.before)},
                                 {"after", Finite(p.after)},
                                 {"absolute", Finite(p.absolute())},
                                 {"relative", relative ? Json(*relative) : Json(nullptr)},
                                 {"gate", std::move(gate)}});
  }
  Json code = Json::array();
  for (const GeneratedCodeChange& c : diff.generated_code) {
    code.push_back(Json{{"model", c.model},
                        {"kind", ast::Spelling(c.model_kind)},
                        {"lines_before", c.lines_before},
                        {"lines_after", c.lines_after}});
  }
  Json poses = Json::array();
  for (const PoseChange& p : diff.poses) {
    poses.push_back(
        Json{{"pose", p.pose}, {"before", Spelling(p.before)}, {"after", Spelling(p.after)}});
  }
  Json motions = Json::array();
  for (const MotionChange& m : diff.motions) {
    motions.push_back(Json{{"process", m.process},
                           {"where", m.where},
                           {"from", m.from},
                           {"to", m.to},
                           {"before", Spelling(m.before)},
                           {"after", Spelling(m.after)}});
  }
  Json root{{"tool", {{"name", "lightrocks"}, {"version", LR_VERSION}}},
            {"kind", "diff"},
            {"schema", 1},
            {"base", VersionJson(diff.base)},
            {"head", VersionJson(diff.head)},
            {"result",
             {{"failed", diff.failed()},
              {"failing_new_findings", diff.FailingNewFindings()},
              {"gates_crossed", diff.CrossedGates()}}},
            {"summary",
             {{"new", diff.Count(FindingState::kNew)},
              {"updated", diff.Count(FindingState::kUpdated)},
              {"absent", diff.Count(FindingState::kAbsent)},
              {"unchanged", diff.Count(FindingState::kUnchanged)}}},
            {"findings", std::move(out_findings)},
            {"files", std::move(files)},
            {"models", std::move(models)},
            {"reached", std::move(reached)},
            {"reachability", std::move(reachability)},
            {"probabilities", std::move(probabilities)},
            {"generated_code", std::move(code)},
            {"workcell", diff.kinematic ? Json(diff.workcell) : Json(nullptr)},
            {"poses", std::move(poses)},
            {"motions", std::move(motions)}};
  return root.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string RenderDiffCodeQuality(const DiffResult& diff) {
  std::vector<Diagnostic> findings;
  std::vector<std::string> fingerprints;
  for (const FindingChange& f : diff.findings) {
    if (f.state != FindingState::kNew && f.state != FindingState::kUpdated) continue;
    findings.push_back(f.finding);
    fingerprints.push_back(f.fingerprint);
  }
  return RenderCodeQuality(findings, diff.sources, fingerprints);
}

}  // namespace lr
