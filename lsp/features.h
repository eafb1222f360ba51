#pragma once
/// What the server's features share: the context a request is answered in, and the table each
/// feature file registers its methods and capabilities into (server.cc calls every Register*).
/// A handler runs on the server's thread, reads the latest snapshot, and never blocks on a check.

#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "lsp/json_rpc.h"
#include "lsp/workspace.h"

namespace lr::lsp {

/// Thrown by a handler to answer with a JSON-RPC error instead of a result.
struct RequestError : std::runtime_error {
  RequestError(int code, const std::string& message) : std::runtime_error(message), code(code) {}
  int code;
};

class Server;

struct RequestContext {
  const Snapshot* snapshot = nullptr;  // latest finished check; null before the first one
  const std::map<std::string, Document>& documents;  // path key → open document, current text
  const Workspace& workspace;
  PositionEncoding encoding = PositionEncoding::kUtf16;
  Server* server = nullptr;  // for features that start background work (verification)
  Json request_id;
  bool answered_later = false;

  /// Answers this request from a thread of its own with what `job` returns: for slow work
  /// (verification, simulation). `job` must own what it reads (copy it from the context).
  void AnswerLater(std::function<Json()> job);

  /// The open document `{"uri": …}` names, or null.
  const Document* DocumentOf(const Json& text_document) const;
  /// The path key of `{"uri": …}`; throws RequestError(kInvalidParams) for a missing or non-file
  /// URI.
  std::string PathOf(const Json& text_document) const;
  /// The current text of the document `{"uri": …}` names: the open buffer's, else the file's as
  /// the snapshot read it; nullopt when the server knows neither.
  std::optional<std::string> TextOf(const Json& text_document) const;
  /// The byte offset of params.position in the document params.textDocument names (the open
  /// buffer's current text, else the snapshot's).
  std::uint32_t OffsetOf(const Json& params) const;
  /// True when the snapshot checked the current text of the document at `path` (or the file on
  /// disk when it is not open): its spans are the document's.
  bool SnapshotIsCurrent(const std::string& path) const;
  /// A protocol Location of `span` in the snapshot.
  Json LocationOf(Span span) const;
  Json RangeOf(Span span) const;
};

using RequestHandler = std::function<Json(RequestContext&, const Json& params)>;

struct FeatureTable {
  std::map<std::string, RequestHandler> requests;
  Json capabilities = Json::object();  // merged into the initialize result's capabilities
};

/// Diagnostics of a snapshot as `textDocument/publishDiagnostics` params, per file path key.
std::map<std::string, Json> DiagnosticsByFile(const Snapshot& snapshot, PositionEncoding encoding,
                                              const std::string& docs_url);
/// The same for any findings over `sources` (a verification's run).
std::map<std::string, Json> DiagnosticsByFile(const std::vector<Diagnostic>& diagnostics,
                                              const SourceManager& sources,
                                              PositionEncoding encoding, const std::string& docs_url);

// One per feature file.
void RegisterNavigation(FeatureTable& table);   // definition, references, rename, hover
void RegisterEditing(FeatureTable& table);      // code actions, formatting
void RegisterCompletion(FeatureTable& table);   // completion
void RegisterStructure(FeatureTable& table);    // symbols, folding, semantic tokens
void RegisterViews(FeatureTable& table);        // net diagram, simulation trace, verify

}  // namespace lr::lsp
