#include "reports/html/html_report.h"

#include <cmath>
#include <initializer_list>
#include <map>
#include <string_view>
#include <vector>

#include "reports/html/charts.h"
#include "reports/html/execution_view.h"
#include "reports/html/html_writer.h"
#include "reports/html/net_diagram.h"
#include "reports/html/page_assets.h"

namespace lr::html {
namespace {

std::string Mm(double metres) { return Number(metres * 1000, 1) + " mm"; }

void WriteSummary(HtmlWriter& out, const ReportData& data) {
  out.Open("section", {{"id", "summary"}});
  out.Element("h2", "Summary");
  out.Open("p").Text("gate: ");
  out.Element("span", data.gate_passed ? "passed" : "failed",
              {{"id", "verdict"}, {"class", data.gate_passed ? "pass" : "fail"}});
  out.Text(" (" + data.gate_rule + ")").Close("p");
  std::size_t by_severity[3] = {0, 0, 0};
  std::map<std::string, std::pair<std::string, std::size_t>> by_code;
  for (const Finding& f : data.findings) {
    by_severity[f.severity == "error" ? 0 : f.severity == "warning" ? 1 : 2]++;
    auto& entry = by_code[f.code];
    entry.first = f.severity;
    ++entry.second;
  }
  out.Open("table", {{"class", "summary"}});
  out.Open("tr")
      .Element("th", "models")
      .Element("td",
               [&] {
                 std::string inputs;
                 for (const std::string& input : data.inputs)
                   inputs += (inputs.empty() ? "" : ", ") + input;
                 return inputs;
               }())
      .Close("tr");
  out.Open("tr").Element("th", "files checked");
  out.Element("td", std::to_string(data.files_checked), {{"class", "num"}}).Close("tr");
  out.Open("tr").Element("th", "nets drawn");
  out.Element("td", std::to_string(data.nets.size()), {{"class", "num"}}).Close("tr");
  const char* names[3] = {"errors", "warnings", "notes"};
  for (int s = 0; s < 3; ++s) {
    out.Open("tr").Element("th", names[s]);
    out.Element("td", std::to_string(by_severity[s]),
                {{"class", "num"}, {"id", std::string("count-") + names[s]}});
    out.Close("tr");
  }
  out.Close("table");
  if (!by_code.empty()) {
    out.Element("h3", "Findings by code");
    out.Open("table", {{"class", "by-code"}});
    out.Open("tr")
        .Element("th", "code")
        .Element("th", "severity")
        .Element("th", "count")
        .Close("tr");
    for (const auto& [code, entry] : by_code) {
      out.Open("tr", {{"data-code", code}});
      out.Open("td").Element("a", code, {{"href", "#finding-code-" + code}}).Close("td");
      out.Element("td", entry.first);
      out.Element("td", std::to_string(entry.second), {{"class", "num"}});
      out.Close("tr");
    }
    out.Close("table");
  }
  out.Element("h3", "Tool and configuration");
  out.Open("table", {{"class", "config"}});
  out.Open("tr").Element("th", "tool").Element("td", "lightrocks " + data.version).Close("tr");
  for (const auto& [key, value] : data.config) {
    out.Open("tr").Element("th", key).Element("td", value).Close("tr");
  }
  out.Close("table");
  out.Close("section");
}

void WriteFinding(HtmlWriter& out, const Finding& f, std::size_t index, bool first_of_code,
                  const ReportData& data) {
  std::vector<std::pair<std::string, std::string>> attributes = {
      {"class", "finding sev-" + f.severity},
      {"id", "finding-" + std::to_string(index)},
      {"data-code", f.code},
      {"data-severity", f.severity}};
  out.Open("article", attributes);
  if (first_of_code) out.Element("span", "", {{"id", "finding-code-" + f.code}});
  out.Open("div", {{"class", "head"}});
  out.Element("span", f.severity + "[" + f.code + "]", {{"class", "severity"}});
  out.Text(": ").Element("span", f.message, {{"class", "message"}}).Close("div");
  if (!f.location.empty()) out.Element("div", f.location, {{"class", "location"}});
  if (!f.excerpt.empty()) {
    out.Open("pre", {{"class", "excerpt"}});
    for (const ExcerptLine& line : f.excerpt) {
      std::string number = std::to_string(line.number);
      if (number.size() < 5) number.insert(0, 5 - number.size(), ' ');
      out.Element("span", number + " | ", {{"class", "ln"}});
      out.Text(line.before).Element("mark", line.marked).Text(line.after).Text("\n");
    }
    out.Close("pre");
  }
  if (!f.notes.empty()) {
    out.Open("ul", {{"class", "notes"}});
    for (const FindingNote& note : f.notes) {
      out.Open("li").Text("note: " + note.message);
      if (!note.location.empty())
        out.Text(" ").Element("span", "(" + note.location + ")", {{"class", "location"}});
      out.Close("li");
    }
    out.Close("ul");
  }
  if (!f.witness.empty()) {
    out.Open("div", {{"class", "witness"}}).Text("witness: ");
    out.Open("ol", {{"class", "witness-path"}});
    out.Element("li", "start");
    for (const std::string& step : f.witness) out.Element("li", step);
    out.Close("ol").Close("div");
  }
  if (!f.help.empty()) out.Element("p", "help: " + f.help, {{"class", "help"}});
  if (f.net >= 0 && f.net < static_cast<int>(data.nets.size())) {
    out.Open("p", {{"class", "see"}});
    out.Element("a", "show in the diagram of " + data.nets[f.net].name,
                {{"href", "#net-" + std::to_string(f.net)}});
    out.Close("p");
  }
  out.Close("article");
}

void WriteFindings(HtmlWriter& out, const ReportData& data) {
  out.Open("section", {{"id", "findings"}, {"data-count", std::to_string(data.findings.size())}});
  out.Element("h2", "Findings (" + std::to_string(data.findings.size()) + ")");
  if (data.findings.empty()) out.Element("p", "No findings.", {{"class", "empty"}});
  std::map<std::string, bool> seen;
  for (std::size_t i = 0; i < data.findings.size(); ++i) {
    const bool first = !seen[data.findings[i].code];
    seen[data.findings[i].code] = true;
    WriteFinding(out, data.findings[i], i, first, data);
  }
  out.Close("section");
}

void WriteDiagrams(HtmlWriter& out, const ReportData& data) {
  out.Open("section", {{"id", "diagrams"}});
  out.Element("h2", "Nets");
  if (data.nets.empty()) {
    out.Element("p", "No skill, task or process among the models.", {{"class", "empty"}});
    out.Close("section");
    return;
  }
  out.Open("p").Element("label", "net: ", {{"for", "net-select"}});
  out.Open("select", {{"id", "net-select"}});
  for (std::size_t k = 0; k < data.nets.size(); ++k) {
    const NetGraph& net = data.nets[k];
    out.Element("option", net.kind + " " + net.qualified_name + (net.requested ? "" : " (used)"),
                {{"value", std::to_string(k)}});
  }
  out.Close("select");
  out.Text(" — click a skill, task or process node to open its net.").Close("p");
  out.Open("p", {{"class", "legend"}});
  for (const auto& [cls, text] :
       std::vector<std::pair<std::string, std::string>>{{"#f8c8c8", "error"},
                                                        {"#fde8b0", "warning"},
                                                        {"#d6e8fa", "note"},
                                                        {"#9cc8ff", "active step"}}) {
    out.Open("span").Element("span", "", {{"class", "swatch"}, {"style", "background:" + cls}});
    out.Text(text).Close("span");
  }
  out.Element("span", "dashed node: unreachable (LR403); dashed red edge: dead transition (LR402)");
  out.Close("p");
  for (std::size_t k = 0; k < data.nets.size(); ++k) {
    const NetGraph& net = data.nets[k];
    out.Open("div", {{"class", k == 0 ? "net" : "net hidden"},
                     {"id", "net-" + std::to_string(k)},
                     {"data-net", std::to_string(k)},
                     {"data-name", net.qualified_name}});
    out.Element("h3", net.kind + " " + net.qualified_name);
    out.Element("p", net.file, {{"class", "location"}});
    out.Raw(NetSvg(net, static_cast<int>(k), "d"));
    // The findings drawn on this net, linked to their full text.
    std::vector<std::pair<std::string, int>> on_net;
    for (const NetNode& node : net.nodes) {
      for (const int f : node.findings) on_net.push_back({node.name, f});
    }
    if (!on_net.empty()) {
      out.Open("ul", {{"class", "net-findings"}});
      for (const auto& [node, f] : on_net) {
        if (f < 0 || f >= static_cast<int>(data.findings.size())) continue;
        const Finding& finding = data.findings[f];
        out.Open("li", {{"class", "sev-" + finding.severity}}).Text(node + ": ");
        out.Element("a", finding.severity + "[" + finding.code + "] " + finding.message,
                    {{"href", "#finding-" + std::to_string(f)}});
        out.Close("li");
      }
      out.Close("ul");
    }
    out.Close("div");
  }
  for (std::size_t a = 0; a < data.actions.size(); ++a) {
    const ActionInfo& action = data.actions[a];
    out.Open("div", {{"class", "action hidden"},
                     {"id", "action-" + std::to_string(a)},
                     {"data-name", action.qualified_name}});
    out.Element("h3", "action " + action.qualified_name);
    out.Element("p", action.file, {{"class", "location"}});
    if (!action.exits.empty()) {
      out.Open("p").Text("outcomes:");
      for (const auto& [outcome, likelihood] : action.exits) {
        out.Text(" ").Element("code",
                              outcome + (likelihood.empty() ? "" : " (p = " + likelihood + ")"));
      }
      out.Close("p");
    }
    for (const int f : action.findings) {
      if (f < 0 || f >= static_cast<int>(data.findings.size())) continue;
      const Finding& finding = data.findings[f];
      out.Open("p", {{"class", "sev-" + finding.severity}});
      out.Element("a", finding.severity + "[" + finding.code + "] " + finding.message,
                  {{"href", "#finding-" + std::to_string(f)}});
      out.Close("p");
    }
    out.Element("pre", action.source, {{"class", "source"}});
    out.Close("div");
  }
  out.Close("section");
}

void WritePoses(HtmlWriter& out, const ReportData& data) {
  out.Open("section", {{"id", "poses"}});
  out.Element("h2", "Taught poses");
  if (data.workcell.empty()) {
    out.Element("p", "No workcell given (`--workcell FILE`): poses and motions were not verified.",
                {{"class", "empty"}});
    out.Close("section");
    return;
  }
  out.Element("p", "workcell " + data.workcell);
  out.Open("table", {{"class", "poses"}});
  out.Open("tr");
  for (const char* h :
       {"pose", "verdict", "joint solution", "clearance", "closest bodies", "joint-limit margin"}) {
    out.Element("th", h);
  }
  out.Close("tr");
  for (const PoseRow& row : data.poses) {
    out.Open("tr", {{"class", row.verdict == "ok" ? "ok" : "bad"}});
    out.Element("td", row.pose).Element("td", row.verdict).Element("td", row.joints);
    out.Element("td", row.clearance ? Mm(*row.clearance) : "—", {{"class", "num"}});
    out.Element("td", row.closest);
    out.Element("td", row.worst_margin_deg ? Number(*row.worst_margin_deg, 1) + " deg" : "—",
                {{"class", "num"}});
    out.Close("tr");
  }
  out.Close("table");
  out.Close("section");
}

// Why an `ok` motion that came closer than the minimum clearance is ok: the minimum is checked
// at the taught poses (LR607), and a compliant motion is meant to end in contact.
std::string VerdictReason(const MotionRow& row, const ReportData& data) {
  bool touches = false;
  for (const ClearancePoint& p : row.profile) touches = touches || p.collision;
  if (row.verdict != "ok" || !row.min_clearance ||
      (*row.min_clearance >= data.min_clearance && !touches)) {
    return {};
  }
  std::string between;
  if (const std::size_t dash = row.closest.find(" – "); dash != std::string::npos) {
    between = " between `" + row.closest.substr(0, dash) + "` and `" +
              row.closest.substr(dash + std::string_view(" – ").size()) + "`";
  } else if (!row.closest.empty()) {
    between = " at `" + row.closest + "`";
  }
  const std::string observed =
      (touches ? "touching" + between : Mm(*row.min_clearance) + between) +
      " is below the minimum clearance of " + Mm(data.min_clearance) + ", and that is ok: ";
  if (row.kind == "compliant") {
    std::string contacts;
    for (const std::string& c : data.compliant_contacts) {
      contacts += (contacts.empty() ? "" : ", ") + c;
    }
    return observed +
           "a compliant motion is meant to end in contact, so it may come closer than the "
           "minimum" +
           (contacts.empty() ? std::string(" (the workcell allows it no contact)")
                             : " and touch what the workcell's `contact` pairs allow (" +
                                   contacts + ")") +
           "; only a collision fails it";
  }
  return observed +
         "nothing collides along the path, and the minimum clearance is checked at the taught "
         "poses (LR607), not along motions";
}

void WriteMotions(HtmlWriter& out, const ReportData& data) {
  out.Open("section", {{"id", "motions"}});
  out.Element("h2", "Motions");
  if (data.workcell.empty()) {
    out.Element("p", "No workcell given.", {{"class", "empty"}});
    out.Close("section");
    return;
  }
  // The simulation meets a motion once per explored path through it: identical rows are one
  // row with the count.
  struct Shown {
    const MotionRow* row;
    std::string plot;
    std::size_t count;
  };
  std::vector<Shown> shown;
  std::map<std::string, std::size_t> index;
  for (const MotionRow& row : data.motions) {
    std::string plot = row.profile.empty() ? std::string()
                                           : ClearancePlotSvg(row.profile, data.min_clearance);
    std::string key;
    for (const std::string* field : std::initializer_list<const std::string*>{
             &row.where, &row.from, &row.to, &row.kind, &row.held, &row.verdict, &row.profile_source,
          &row.closest, &plot}) {
      key += *field + '\n';
    }
    key += (row.min_clearance ? Mm(*row.min_clearance) : "-") + '\n' + Number(row.duration, 2);
    auto [it, added] = index.emplace(std::move(key), shown.size());
    if (added) {
      shown.push_back({&row, std::move(plot), 1});
    } else {
      ++shown[it->second].count;
    }
  }
  out.Element("p",
              std::to_string(data.motions.size()) + " motions checked on the explored paths, " +
                  std::to_string(shown.size()) + " different; `runs` counts the identical ones.",
              {{"class", "motions-summary"}});
  out.Open("table", {{"class", "motions"}});
  out.Open("tr");
  for (const char* h : {"action", "from", "to", "kind", "held", "verdict", "min clearance",
                        "duration", "runs", "clearance along the path"}) {
    out.Element("th", h);
  }
  out.Close("tr");
  for (const Shown& shown_row : shown) {
    const MotionRow& row = *shown_row.row;
    out.Open("tr", {{"class", row.verdict == "ok" ? "ok" : "bad"},
                    {"data-runs", std::to_string(shown_row.count)}});
    out.Element("td", row.where)
        .Element("td", row.from)
        .Element("td", row.to)
        .Element("td", row.kind);
    out.Element("td", row.held.empty() ? "—" : row.held);
    out.Open("td", {{"class", "verdict"}}).Text(row.verdict);
    const std::string reason = VerdictReason(row, data);
    if (!reason.empty()) out.Element("div", reason, {{"class", "why"}});
    out.Close("td");
    out.Element("td", row.min_clearance ? Mm(*row.min_clearance) : "—", {{"class", "num"}});
    out.Element("td", Number(row.duration, 2) + " s", {{"class", "num"}});
    out.Element("td", "×" + std::to_string(shown_row.count), {{"class", "num runs"}});
    out.Open("td", {{"class", "plot"}});
    if (!shown_row.plot.empty()) out.Raw(shown_row.plot);
    if (!row.profile_source.empty())
      out.Element("div", row.profile_source, {{"class", "location"}});
    out.Close("td");
    out.Close("tr");
  }
  out.Close("table");
  out.Close("section");
}

void WriteProbabilities(HtmlWriter& out, const ReportData& data) {
  out.Open("section", {{"id", "probabilities"}});
  out.Element("h2", "Outcome probabilities and expected cycle time");
  if (data.probabilities.empty()) {
    out.Element("p", "No net analysed.", {{"class", "empty"}});
    out.Close("section");
    return;
  }
  std::vector<Bar> times;
  for (const NetProbability& p : data.probabilities) {
    if (p.solved && p.expected_time) {
      times.push_back({p.net, *p.expected_time, Number(*p.expected_time, 2) + " s", "other"});
    }
  }
  if (!times.empty()) {
    out.Element("h3", "Expected cycle time per net");
    out.Raw(BarChartSvg(times));
  }
  for (const NetProbability& p : data.probabilities) {
    out.Open("div", {{"class", "net-probability"}, {"data-net", p.net}});
    out.Element("h3", p.net);
    if (!p.solved) {
      out.Element("p", "not analysed: " + p.error, {{"class", "empty"}});
      out.Close("div");
      continue;
    }
    std::vector<Bar> bars;
    for (const auto& [outcome, probability] : p.outcomes) {
      bool success = false;
      for (const std::string& s : p.success) success = success || s == outcome;
      bars.push_back({outcome, probability, Number(probability, 4), success ? "ok" : "fail"});
    }
    if (p.stuck > 0) bars.push_back({"stuck", p.stuck, Number(p.stuck, 4), "fail"});
    if (p.livelock > 0)
      bars.push_back({"never finishes", p.livelock, Number(p.livelock, 4), "fail"});
    out.Raw(BarChartSvg(bars, 1));
    out.Element("p", "success " + Number(p.success_probability, 4) + "; expected time " +
                         (p.expected_time ? Number(*p.expected_time, 3) + " s" : "unbounded"));
    out.Close("div");
  }
  out.Close("section");
}

}  // namespace

std::string RenderHtmlReport(const ReportData& data) {
  HtmlWriter out;
  out.Raw("<!DOCTYPE html>\n");
  out.Open("html", {{"xmlns", "http://www.w3.org/1999/xhtml"}, {"lang", "en"}});
  out.Open("head");
  out.Void("meta", {{"charset", "utf-8"}});
  out.Void("meta", {{"name", "viewport"}, {"content", "width=device-width, initial-scale=1"}});
  out.Void("meta", {{"name", "generator"}, {"content", "lightrocks " + data.version}});
  out.Element("title", data.title);
  out.Style(PageStyle());
  out.Close("head");
  out.Open("body");
  out.Open("header");
  out.Element("h1", data.title);
  out.Element("p", "lightrocks " + data.version +
                       (data.timestamp.empty() ? std::string() : ", written " + data.timestamp));
  out.Close("header");
  out.Open("nav");
  for (const auto& [id, text] :
       std::vector<std::pair<std::string, std::string>>{{"summary", "Summary"},
                                                        {"findings", "Findings"},
                                                        {"diagrams", "Nets"},
                                                        {"poses", "Poses"},
                                                        {"motions", "Motions"},
                                                        {"probabilities", "Probabilities"},
                                                        {"execution", "Execution"}}) {
    out.Element("a", text, {{"href", "#" + id}});
  }
  out.Close("nav");
  WriteSummary(out, data);
  WriteFindings(out, data);
  WriteDiagrams(out, data);
  WritePoses(out, data);
  WriteMotions(out, data);
  WriteProbabilities(out, data);
  WriteExecutionView(out, data.traces, data.nets);
  out.Script(TraceDataScript(data.traces));
  out.Script(PageScript());
  out.Close("body");
  out.Close("html");
  return out.Take() + "\n";
}

}  // namespace lr::html
