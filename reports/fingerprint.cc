#include "reports/fingerprint.h"

#include <cstdio>
#include <filesystem>

#include "reports/location.h"

namespace lr {
namespace {

std::uint64_t Fnv1a(std::string_view text, std::uint64_t hash = 0xcbf29ce484222325ull) {
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ull;
  }
  return hash;
}

std::string PercentEncode(std::string_view path) {
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '.' || c == '-' || c == '_' || c == '~') {
      out += static_cast<char>(c);
    } else {
      char buffer[4];
      std::snprintf(buffer, sizeof buffer, "%%%02X", c);
      out += buffer;
    }
  }
  return out;
}

}  // namespace

std::string_view TrimBlanks(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

std::string Fingerprint(Code code, const std::string* path, std::string_view line,
                        std::string_view message) {
  std::uint64_t hash = Fnv1a(Info(code).name);
  if (path != nullptr) {
    hash = Fnv1a("\n" + *path + "\n", hash);
    hash = Fnv1a(line, hash);
  }
  hash = Fnv1a("\n", hash);
  hash = Fnv1a(message, hash);
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(hash));
  return buffer;
}

std::string Fingerprint(const Diagnostic& diagnostic, const SourceManager& sources) {
  if (!diagnostic.span.valid()) return Fingerprint(diagnostic.code, nullptr, {}, diagnostic.message);
  const SourceFile& file = sources.file(diagnostic.span.file);
  return Fingerprint(diagnostic.code, &file.path(),
                     TrimBlanks(file.Line(file.Locate(diagnostic.span.begin).line)),
                     diagnostic.message);
}

std::string ArtifactUri(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec).lexically_normal();
  const fs::path cwd = fs::current_path(ec);
  const fs::path relative = absolute.lexically_relative(cwd);
  if (!relative.empty() && relative.begin()->string() != "..") {
    return PercentEncode(relative.generic_string());
  }
  return "file://" + PercentEncode(absolute.generic_string());
}

}  // namespace lr
