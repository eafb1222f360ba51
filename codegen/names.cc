#include "codegen/names.h"

namespace lr {

NameScope::NameScope(const std::set<std::string, std::less<>>& reserved) : reserved_(reserved) {}

const std::string& NameScope::Get(std::string_view name) {
  if (auto it = given_.find(name); it != given_.end()) return it->second;
  std::string id;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    id += ok ? c : '_';
  }
  if (id.empty() || (id[0] >= '0' && id[0] <= '9')) id = "_" + id;
  // Names with a double underscore are the generator's own (and reserved in C++).
  for (std::size_t at = id.find("__"); at != std::string::npos; at = id.find("__")) id.erase(at, 1);
  std::string candidate = id;
  for (int n = 2; reserved_.contains(candidate) || used_.contains(candidate); ++n) {
    candidate = id + "_" + std::to_string(n);
  }
  used_.insert(candidate);
  return given_.emplace(std::string(name), candidate).first->second;
}

std::string XmlEscape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n') out += c;
    }
  }
  return out;
}

std::string DotEscape(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out;
}

}  // namespace lr
