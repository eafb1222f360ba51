#include "codegen/literals.h"

#include <cstdio>

namespace lr {

std::string Number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  std::string text = buffer;
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

std::string StringLiteral(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\%03o", static_cast<unsigned char>(c));
      out += buffer;
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string UnitSuffix(const Type& type) {
  if (type.kind != Type::Kind::kQuantity) return {};
  std::string unit;
  for (char c : DimensionString(type.dimension)) {
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) {
      unit += c;
    } else if (c == '/') {
      unit += "_per_";
    } else if (!unit.empty() && unit.back() != '_') {
      unit += '_';
    }
  }
  return unit.empty() ? std::string() : "_" + unit;
}

}  // namespace lr
