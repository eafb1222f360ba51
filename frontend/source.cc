#include "frontend/source.h"

#include <algorithm>
#include <cstring>

namespace lr {

Span Cover(Span a, Span b) {
  if (!a.valid()) return b;
  if (!b.valid() || a.file != b.file) return a;
  return Span{a.file, std::min(a.begin, b.begin), std::max(a.end, b.end)};
}

SourceFile::SourceFile(std::string path, std::string text)
    : path_(std::move(path)), text_(std::move(text)) {
  line_starts_.reserve(1 + static_cast<std::size_t>(std::count(text_.begin(), text_.end(), '\n')));
  line_starts_.push_back(0);
  // memchr skips to each line break (a byte loop was 2 % of loading a large file).
  const char* const begin = text_.data();
  const char* const end = begin + text_.size();
  for (const char* at = begin; (at = static_cast<const char*>(std::memchr(
                                    at, '\n', static_cast<std::size_t>(end - at)))) != nullptr;) {
    ++at;
    line_starts_.push_back(static_cast<std::uint32_t>(at - begin));
  }
}

LineCol SourceFile::Locate(std::uint32_t offset) const {
  offset = std::min<std::uint32_t>(offset, static_cast<std::uint32_t>(text_.size()));
  auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const auto line_index = static_cast<std::uint32_t>(it - line_starts_.begin() - 1);
  const std::uint32_t start = line_starts_[line_index];
  const std::string_view before(text_.data() + start, offset - start);
  return LineCol{line_index + 1, CountCodePoints(before) + 1};
}

std::string_view SourceFile::Line(std::uint32_t line) const {
  if (line == 0 || line > line_starts_.size()) return {};
  const std::uint32_t start = line_starts_[line - 1];
  std::uint32_t end = line < line_starts_.size() ? line_starts_[line] - 1
                                                 : static_cast<std::uint32_t>(text_.size());
  if (end > start && text_[end - 1] == '\r') --end;
  return std::string_view(text_.data() + start, end - start);
}

FileId SourceManager::Reserve(std::size_t count) {
  const auto first = static_cast<FileId>(files_.size());
  files_.resize(files_.size() + count);
  return first;
}

void SourceManager::Fill(FileId id, std::string path, std::string text) {
  files_[id] = std::make_shared<const SourceFile>(std::move(path), std::move(text));
}

void SourceManager::Replace(FileId id, std::string text) {
  files_[id] = std::make_shared<const SourceFile>(files_[id]->path(), std::move(text));
}

FileId SourceManager::Add(std::string path, std::string text) {
  files_.push_back(std::make_shared<const SourceFile>(std::move(path), std::move(text)));
  return static_cast<FileId>(files_.size() - 1);
}

std::uint32_t CountCodePoints(std::string_view text) {
  std::uint32_t count = 0;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t len = 1;
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) len = 3;
    else if (c >= 0xF0 && c <= 0xF4) len = 4;
    bool ok = i + len <= text.size();
    for (std::size_t k = 1; ok && k < len; ++k) {
      ok = (static_cast<unsigned char>(text[i + k]) & 0xC0) == 0x80;
    }
    i += ok ? len : 1;
    ++count;
  }
  return count;
}

}  // namespace lr
