#pragma once
/// Builds well-formed, XHTML-compatible HTML: every text and attribute value escaped, every
/// element closed (void elements as `<br/>`), scripts and styles in CDATA sections, so that the
/// page is both HTML5 for browsers and XML for the structure tests.

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lr::html {

/// `&`, `<`, `>`, `"` and `'` as character references: safe in text and in quoted attributes.
std::string Escape(std::string_view text);
/// A JSON string literal (with quotes) that is also safe inside a `<script>` element and a CDATA
/// section: `<`, `>` and `&` become `\u003c`, `\u003e` and `\u0026`.
std::string JsonString(std::string_view text);
/// A number as JSON and SVG want it: fixed `digits` after the point, trailing zeros cut, never
/// `-0`, `nan` or `inf` (0 instead; callers keep non-finite values out).
std::string Number(double value, int digits = 4);

using Attributes = std::initializer_list<std::pair<std::string_view, std::string_view>>;

class HtmlWriter {
 public:
  /// `<tag a="v">`; values are escaped.
  HtmlWriter& Open(std::string_view tag, Attributes attributes = {});
  HtmlWriter& Open(std::string_view tag,
                   const std::vector<std::pair<std::string, std::string>>& attributes);
  /// Closes the innermost open element. @pre it is `tag` (aborts otherwise: a renderer bug).
  HtmlWriter& Close(std::string_view tag);
  /// `<tag …>text</tag>` with `text` escaped.
  HtmlWriter& Element(std::string_view tag, std::string_view text, Attributes attributes = {});
  /// `<tag …/>`, for void elements (`meta`, `input`, `br`).
  HtmlWriter& Void(std::string_view tag, Attributes attributes = {});
  HtmlWriter& Text(std::string_view text);
  /// Markup produced by another renderer of this folder (SVG); not escaped.
  HtmlWriter& Raw(std::string_view markup);
  /// `<script>` or `<style>` whose body sits in a CDATA section behind a comment marker, as
  /// both HTML and XML parsers accept. @pre `body` holds no `]]>`.
  HtmlWriter& Script(std::string_view body, std::string_view type = {});
  HtmlWriter& Style(std::string_view body);

  /// The document; @pre every element is closed.
  std::string Take();

 private:
  std::string out_;
  std::vector<std::string> open_;
};

}  // namespace lr::html
