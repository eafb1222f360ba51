// Edits the server proposes: quick fixes from the findings' fixes, and formatting through the
// pretty printer that `lightrocks fmt` uses.
#include <set>

#include "frontend/parser.h"
#include "frontend/printer.h"
#include "lsp/features.h"

namespace lr::lsp {
namespace {

bool Overlaps(const Json& a, const Json& b) {
  const auto before = [](const Json& p, const Json& q) {  // p < q
    return p["line"].get<long>() < q["line"].get<long>() ||
           (p["line"] == q["line"] && p["character"].get<long>() < q["character"].get<long>());
  };
  // Touching ranges count: a cursor at the end of a misspelt name asks for its fix.
  return !before(a["end"], b["start"]) && !before(b["end"], a["start"]);
}

bool IsRange(const Json& range) {
  const auto is_position = [](const Json& p) {
    return p.is_object() && p.contains("line") && p["line"].is_number_integer() &&
           p.contains("character") && p["character"].is_number_integer();
  };
  return range.is_object() && range.contains("start") && range.contains("end") &&
         is_position(range["start"]) && is_position(range["end"]);
}

// The quick fixes one protocol diagnostic carries in `data.fixes` (diagnostics.cc).
void AddFixes(const Json& diagnostic, Json& actions, std::set<std::string>& seen) {
  if (!diagnostic.is_object() || !diagnostic.contains("data") || !diagnostic["data"].is_object()) return;
  const Json& fixes = diagnostic["data"].value("fixes", Json::array());
  if (!fixes.is_array()) return;
  for (const Json& fix : fixes) {
    if (!fix.is_object() || !fix.contains("edits") || !fix["edits"].is_array()) continue;
    Json changes = Json::object();
    for (const Json& edit : fix["edits"]) {
      if (!edit.is_object() || !edit.contains("uri") || !edit["uri"].is_string() ||
          !IsRange(edit.value("range", Json())) || !edit.contains("newText") ||
          !edit["newText"].is_string()) {
        continue;
      }
      changes[edit["uri"].get<std::string>()].push_back(
          {{"range", edit["range"]}, {"newText", edit["newText"]}});
    }
    if (changes.empty()) continue;
    const std::string title = fix.value("title", "apply the fix");
    const std::string key = title + changes.dump();
    if (!seen.insert(key).second) continue;
    actions.push_back({{"title", title},
                       {"kind", "quickfix"},
                       {"diagnostics", Json::array({diagnostic})},
                       {"isPreferred", true},
                       {"edit", {{"changes", changes}}}});
  }
}

Json CodeActions(RequestContext& context, const Json& params) {
  const Json text_document = params.value("textDocument", Json::object());
  const std::string path = context.PathOf(text_document);
  const Json range = params.value("range", Json());
  if (!IsRange(range)) throw RequestError(error_code::kInvalidParams, "range is missing");
  Json actions = Json::array();
  std::set<std::string> seen;
  // The diagnostics the client sends back carry their fixes; those of the snapshot are used
  // too, when it checked the text the client sees (a client that drops `data`).
  const Json context_json = params.value("context", Json::object());
  if (context_json.is_object()) {
    for (const Json& diagnostic : context_json.value("diagnostics", Json::array())) {
      AddFixes(diagnostic, actions, seen);
    }
  }
  if (context.snapshot != nullptr && context.SnapshotIsCurrent(path)) {
    const std::map<std::string, Json> by_file = DiagnosticsByFile(*context.snapshot, context.encoding, "");
    if (const auto it = by_file.find(path); it != by_file.end()) {
      for (const Json& diagnostic : it->second["diagnostics"]) {
        if (Overlaps(diagnostic["range"], range)) AddFixes(diagnostic, actions, seen);
      }
    }
  }
  return actions;
}

Json Formatting(RequestContext& context, const Json& params) {
  const Json text_document = params.value("textDocument", Json::object());
  const std::string path = context.PathOf(text_document);
  const std::optional<std::string> current = context.TextOf(text_document);
  if (!current) return nullptr;
  const std::string& text = *current;
  SourceManager sources;
  const FileId id = sources.Add(path, text);
  DiagnosticSink sink;
  const ast::ModelFile tree = Parse(sources.file(id), id, sink);
  // A file with syntax errors is not formatted: the printer prints what the tree holds.
  for (const Diagnostic& d : sink.diagnostics()) {
    if (d.severity == Severity::kError) return nullptr;
  }
  const std::string formatted = PrintModelFile(tree, sources.file(id));
  if (formatted == text) return Json::array();
  // One edit over the part that differs, so that the editor keeps the cursor and folds.
  std::size_t prefix = 0;
  while (prefix < text.size() && prefix < formatted.size() && text[prefix] == formatted[prefix]) ++prefix;
  std::size_t suffix = 0;
  while (suffix < text.size() - prefix && suffix < formatted.size() - prefix &&
         text[text.size() - 1 - suffix] == formatted[formatted.size() - 1 - suffix]) {
    ++suffix;
  }
  // Keep UTF-8 sequences whole: back off to a character boundary.
  const auto continuation = [](char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; };
  while (prefix > 0 && continuation(text[prefix])) --prefix;
  while (suffix > 0 && continuation(text[text.size() - suffix])) --suffix;
  const LineIndex lines(text);
  return Json::array({{{"range", lines.Range(static_cast<std::uint32_t>(prefix),
                                             static_cast<std::uint32_t>(text.size() - suffix),
                                             context.encoding)},
                       {"newText", formatted.substr(prefix, formatted.size() - prefix - suffix)}}});
}

}  // namespace

void RegisterEditing(FeatureTable& table) {
  table.requests["textDocument/codeAction"] = CodeActions;
  table.requests["textDocument/formatting"] = Formatting;
  table.capabilities["codeActionProvider"] = {{"codeActionKinds", Json::array({"quickfix"})}};
  table.capabilities["documentFormattingProvider"] = true;
}

}  // namespace lr::lsp
