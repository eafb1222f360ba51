#pragma once
/// What the protocol and the toolkit disagree on: documents are named by URIs, not paths, and
/// positions are 0-based lines and characters counted in UTF-16 code units (or UTF-8 bytes, when
/// the client accepts that encoding), not byte offsets.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace lr::lsp {

/// The absolute, lexically normal path of a `file:` URI (percent-decoded); empty for any other
/// scheme (`untitled:`) or a malformed URI.
std::string PathFromUri(std::string_view uri);
/// The `file://` URI of an absolute path, reserved characters percent-encoded.
std::string UriFromPath(std::string_view path);

enum class PositionEncoding { kUtf16, kUtf8 };

/// Line starts of one text, for conversions between byte offsets and protocol positions.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text);

  /// The byte offset of a protocol position; positions past the end of a line or of the text
  /// are clamped to it, as the protocol asks.
  std::uint32_t Offset(std::uint32_t line, std::uint32_t character, PositionEncoding encoding) const;
  std::uint32_t Offset(const nlohmann::json& position, PositionEncoding encoding) const;
  /// `{"line": …, "character": …}` of a byte offset (clamped to the text).
  nlohmann::json Position(std::uint32_t offset, PositionEncoding encoding) const;
  nlohmann::json Range(std::uint32_t begin, std::uint32_t end, PositionEncoding encoding) const;
  std::uint32_t line_count() const { return static_cast<std::uint32_t>(starts_.size()); }
  /// Byte offset where 0-based `line` starts.
  std::uint32_t LineStart(std::uint32_t line) const;
  std::string_view text() const { return text_; }

 private:
  std::string_view text_;
  std::vector<std::uint32_t> starts_;
};

}  // namespace lr::lsp
