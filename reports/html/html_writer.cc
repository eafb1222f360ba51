#include "reports/html/html_writer.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace lr::html {
namespace {

// A renderer that closes the wrong element has a bug; the page would be malformed.
void Require(bool condition, const char* what) {
  if (!condition) {
    std::fputs(what, stderr);
    std::fputc('\n', stderr);
    std::abort();
  }
}

void AppendAttributes(std::string& out, std::string_view name, std::string_view value) {
  out += ' ';
  out += name;
  out += "=\"";
  out += Escape(value);
  out += '"';
}

// The length of the valid UTF-8 sequence at `text[i]`, 0 when it is not one.
std::size_t Utf8Length(std::string_view text, std::size_t i) {
  const auto c = static_cast<unsigned char>(text[i]);
  const std::size_t length = c < 0x80                 ? 1
                             : c >= 0xC2 && c <= 0xDF ? 2
                             : c >= 0xE0 && c <= 0xEF ? 3
                             : c >= 0xF0 && c <= 0xF4 ? 4
                                                      : 0;
  if (length == 0 || i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return 0;
  }
  return length;
}

}  // namespace

std::string Escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (static_cast<unsigned char>(c) >= 0x80) {
      // Model files may hold any bytes; the page stays valid UTF-8.
      const std::size_t length = Utf8Length(text, i);
      if (length == 0) {
        out += "\xEF\xBF\xBD";
      } else {
        out.append(text.substr(i, length));
        i += length - 1;
      }
      continue;
    }
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        // Control characters other than tab and newline are not allowed in XML.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') {
          out += "&#xFFFD;";
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::string JsonString(std::string_view text) {
  std::string out = "\"";
  char buffer[8];
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '<':
        out += "\\u003c";
        break;
      case '>':
        out += "\\u003e";
        break;
      case '&':
        out += "\\u0026";
        break;
      default:
        if (u < 0x20) {
          std::snprintf(buffer, sizeof buffer, "\\u%04x", u);
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string Number(double value, int digits) {
  if (!std::isfinite(value)) value = 0;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  std::string out = buffer;
  if (out.find('.') != std::string::npos) {
    while (out.back() == '0') out.pop_back();
    if (out.back() == '.') out.pop_back();
  }
  if (out == "-0") out = "0";
  return out;
}

namespace {

// An opening tag with escaped attributes, for either kind of attribute list.
template <typename List>
void AppendOpeningTag(std::string& out, std::string_view tag, const List& attributes) {
  out += '<';
  out += tag;
  for (const auto& [name, value] : attributes) AppendAttributes(out, name, value);
  out += '>';
}

}  // namespace

HtmlWriter& HtmlWriter::Open(std::string_view tag, Attributes attributes) {
  AppendOpeningTag(out_, tag, attributes);
  open_.emplace_back(tag);
  return *this;
}

HtmlWriter& HtmlWriter::Open(std::string_view tag,
                             const std::vector<std::pair<std::string, std::string>>& attributes) {
  AppendOpeningTag(out_, tag, attributes);
  open_.emplace_back(tag);
  return *this;
}

HtmlWriter& HtmlWriter::Close(std::string_view tag) {
  Require(!open_.empty() && open_.back() == tag,
          "lr::html::HtmlWriter::Close: not the open element");
  out_ += "</";
  out_ += tag;
  out_ += '>';
  open_.pop_back();
  return *this;
}

HtmlWriter& HtmlWriter::Element(std::string_view tag, std::string_view text,
                                Attributes attributes) {
  Open(tag, attributes);
  Text(text);
  return Close(tag);
}

HtmlWriter& HtmlWriter::Void(std::string_view tag, Attributes attributes) {
  out_ += '<';
  out_ += tag;
  for (const auto& [name, value] : attributes) AppendAttributes(out_, name, value);
  out_ += "/>";
  return *this;
}

HtmlWriter& HtmlWriter::Text(std::string_view text) {
  out_ += Escape(text);
  return *this;
}

HtmlWriter& HtmlWriter::Raw(std::string_view markup) {
  out_ += markup;
  return *this;
}

HtmlWriter& HtmlWriter::Script(std::string_view body, std::string_view type) {
  Require(body.find("]]>") == std::string_view::npos,
          "lr::html::HtmlWriter::Script: `]]>` in body");
  if (type.empty()) {
    Open("script");
  } else {
    Open("script", {{"type", type}});
  }
  // `//` hides the CDATA markers from JavaScript; an XML parser sees one CDATA section.
  out_ += "//<![CDATA[\n";
  out_ += body;
  out_ += "\n//]]>";
  return Close("script");
}

HtmlWriter& HtmlWriter::Style(std::string_view body) {
  Require(body.find("]]>") == std::string_view::npos, "lr::html::HtmlWriter::Style: `]]>` in body");
  Open("style");
  out_ += "/*<![CDATA[*/\n";
  out_ += body;
  out_ += "\n/*]]>*/";
  return Close("style");
}

std::string HtmlWriter::Take() {
  Require(open_.empty(), "lr::html::HtmlWriter::Take: an element is still open");
  return std::move(out_);
}

}  // namespace lr::html
