#include "lsp/text.h"

#include <algorithm>
#include <filesystem>

namespace lr::lsp {
namespace {

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The length in bytes of the UTF-8 sequence starting with `lead` (1 for an invalid byte).
std::uint32_t SequenceLength(unsigned char lead) {
  if (lead < 0x80) return 1;
  if ((lead & 0xE0) == 0xC0) return 2;
  if ((lead & 0xF0) == 0xE0) return 3;
  if ((lead & 0xF8) == 0xF0) return 4;
  return 1;
}

}  // namespace

std::string PathFromUri(std::string_view uri) {
  constexpr std::string_view kScheme = "file://";
  if (uri.size() < kScheme.size() || uri.substr(0, kScheme.size()) != kScheme) return {};
  std::string_view rest = uri.substr(kScheme.size());
  // `file://localhost/…` and `file:///…`; another authority is a network path we do not read.
  if (rest.substr(0, 9) == "localhost") rest.remove_prefix(9);
  if (rest.empty() || rest.front() != '/') return {};
  if (const auto query = rest.find_first_of("?#"); query != std::string_view::npos) {
    rest = rest.substr(0, query);
  }
  std::string path;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    if (rest[i] == '%') {
      const int high = i + 1 < rest.size() ? HexValue(rest[i + 1]) : -1;
      const int low = i + 2 < rest.size() ? HexValue(rest[i + 2]) : -1;
      if (high < 0 || low < 0) return {};
      const char c = static_cast<char>(high * 16 + low);
      if (c == '\0') return {};
      path.push_back(c);
      i += 2;
    } else {
      path.push_back(rest[i]);
    }
  }
  return std::filesystem::path(path).lexically_normal().generic_string();
}

std::string UriFromPath(std::string_view path) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string uri = "file://";
  for (const char ch : path) {
    const auto c = static_cast<unsigned char>(ch);
    const bool plain = std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' ||
                       c == '~';
    if (plain) {
      uri.push_back(ch);
    } else {
      uri.push_back('%');
      uri.push_back(kHex[c >> 4]);
      uri.push_back(kHex[c & 15]);
    }
  }
  return uri;
}

LineIndex::LineIndex(std::string_view text) : text_(text) {
  starts_.push_back(0);
  for (std::uint32_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') starts_.push_back(i + 1);
  }
}

std::uint32_t LineIndex::LineStart(std::uint32_t line) const {
  return line < starts_.size() ? starts_[line] : static_cast<std::uint32_t>(text_.size());
}

std::uint32_t LineIndex::Offset(std::uint32_t line, std::uint32_t character,
                                PositionEncoding encoding) const {
  if (line >= starts_.size()) return static_cast<std::uint32_t>(text_.size());
  const std::uint32_t begin = starts_[line];
  std::uint32_t end = line + 1 < starts_.size() ? starts_[line + 1] - 1
                                                : static_cast<std::uint32_t>(text_.size());
  if (end > begin && text_[end - 1] == '\r') --end;
  if (encoding == PositionEncoding::kUtf8) return std::min(end, begin + character);
  std::uint32_t offset = begin;
  std::uint32_t units = 0;
  while (offset < end && units < character) {
    const std::uint32_t length = SequenceLength(static_cast<unsigned char>(text_[offset]));
    units += length == 4 ? 2 : 1;  // beyond the BMP: a surrogate pair
    offset = std::min(end, offset + length);
  }
  return offset;
}

std::uint32_t LineIndex::Offset(const nlohmann::json& position, PositionEncoding encoding) const {
  const auto number = [&](const char* key) -> std::uint32_t {
    const auto it = position.find(key);
    if (it == position.end() || !it->is_number_integer()) return 0;
    const auto value = it->get<std::int64_t>();
    return value < 0 ? 0 : static_cast<std::uint32_t>(std::min<std::int64_t>(value, UINT32_MAX));
  };
  if (!position.is_object()) return 0;
  return Offset(number("line"), number("character"), encoding);
}

nlohmann::json LineIndex::Position(std::uint32_t offset, PositionEncoding encoding) const {
  offset = std::min(offset, static_cast<std::uint32_t>(text_.size()));
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), offset);
  const auto line = static_cast<std::uint32_t>(it - starts_.begin() - 1);
  const std::uint32_t begin = starts_[line];
  std::uint32_t character = 0;
  if (encoding == PositionEncoding::kUtf8) {
    character = offset - begin;
  } else {
    for (std::uint32_t at = begin; at < offset;) {
      const std::uint32_t length = SequenceLength(static_cast<unsigned char>(text_[at]));
      character += length == 4 ? 2 : 1;
      at += length;
    }
  }
  return {{"line", line}, {"character", character}};
}

nlohmann::json LineIndex::Range(std::uint32_t begin, std::uint32_t end,
                                PositionEncoding encoding) const {
  return {{"start", Position(begin, encoding)}, {"end", Position(std::max(begin, end), encoding)}};
}

}  // namespace lr::lsp
