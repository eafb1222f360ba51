#include "lsp/features.h"
#include "lsp/server.h"

namespace lr::lsp {

void RequestContext::AnswerLater(std::function<Json()> job) {
  answered_later = true;
  server->RunInBackground(request_id, std::move(job));
}

std::string RequestContext::PathOf(const Json& text_document) const {
  if (!text_document.is_object() || !text_document.contains("uri") ||
      !text_document["uri"].is_string()) {
    throw RequestError(error_code::kInvalidParams, "textDocument.uri is missing");
  }
  std::string path = PathFromUri(text_document["uri"].get<std::string>());
  if (path.empty()) {
    throw RequestError(error_code::kInvalidParams,
                       "`" + text_document["uri"].get<std::string>() + "` is no file: URI");
  }
  return path;
}

const Document* RequestContext::DocumentOf(const Json& text_document) const {
  const auto it = documents.find(PathOf(text_document));
  return it == documents.end() ? nullptr : &it->second;
}

std::optional<std::string> RequestContext::TextOf(const Json& text_document) const {
  if (const Document* document = DocumentOf(text_document)) return document->text;
  if (snapshot != nullptr) {
    if (const LoadedFile* file = snapshot->FileAt(PathOf(text_document))) {
      return std::string(snapshot->run->models.sources.file(file->id).text());
    }
  }
  return std::nullopt;
}

std::uint32_t RequestContext::OffsetOf(const Json& params) const {
  const Json text_document = params.value("textDocument", Json::object());
  const Json position = params.value("position", Json::object());
  if (const Document* document = DocumentOf(text_document)) {
    return LineIndex(document->text).Offset(position, encoding);
  }
  if (snapshot != nullptr) {
    if (const LoadedFile* file = snapshot->FileAt(PathOf(text_document))) {
      return snapshot->Lines(file->id).Offset(position, encoding);
    }
  }
  return 0;
}

bool RequestContext::SnapshotIsCurrent(const std::string& path) const {
  if (snapshot == nullptr) return false;
  const auto document = documents.find(path);
  const std::string* checked = snapshot->overlays.Find(path);
  if (document == documents.end()) return checked == nullptr;
  return checked != nullptr && *checked == document->second.text;
}

Json RequestContext::RangeOf(Span span) const {
  if (snapshot == nullptr || !span.valid()) return nullptr;
  return snapshot->Lines(span.file).Range(span.begin, span.end, encoding);
}

Json RequestContext::LocationOf(Span span) const {
  if (snapshot == nullptr || !span.valid()) return nullptr;
  return {{"uri", UriFromPath(snapshot->PathOf(span.file))}, {"range", RangeOf(span)}};
}

}  // namespace lr::lsp
