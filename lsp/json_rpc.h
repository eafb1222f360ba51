#pragma once
/// JSON-RPC 2.0 messages framed as the Language Server Protocol frames them on a byte stream:
/// `Content-Length: N\r\n` (other headers ignored) `\r\n`, then N bytes of UTF-8 JSON.

#include <cstddef>
#include <iosfwd>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

namespace lr::lsp {

using Json = nlohmann::json;

enum class ReadStatus {
  kMessage,    // `body` holds one message's bytes
  kEnd,        // the stream ended (cleanly, or in the middle of a header)
  kMalformed,  // a header without a usable Content-Length, or a body too large: skipped
};

/// Reads the next framed message. A malformed header is skipped up to its blank line; a body
/// larger than `max_bytes` is read and dropped, so that one bad message never desynchronises
/// the stream. `error` says what was wrong.
ReadStatus ReadMessage(std::istream& in, std::string& body, std::string& error,
                       std::size_t max_bytes = std::size_t{512} << 20);

/// Writes messages from several threads without interleaving them.
class Writer {
 public:
  explicit Writer(std::ostream& out) : out_(out) {}
  void Send(const Json& message);

 private:
  std::ostream& out_;
  std::mutex mutex_;
};

/// The JSON-RPC error codes the server answers with.
namespace error_code {
inline constexpr int kParseError = -32700;
inline constexpr int kInvalidRequest = -32600;
inline constexpr int kMethodNotFound = -32601;
inline constexpr int kInvalidParams = -32602;
inline constexpr int kInternalError = -32603;
inline constexpr int kServerNotInitialized = -32002;
inline constexpr int kRequestCancelled = -32800;
inline constexpr int kContentModified = -32801;
}  // namespace error_code

}  // namespace lr::lsp
