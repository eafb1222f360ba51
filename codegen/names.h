#pragma once
/// Names from models made safe for a target language: identifiers that are reserved words, or
/// that two model names map to, get a suffix; text is escaped for the target's strings.

#include <map>
#include <set>
#include <string>
#include <string_view>

namespace lr {

/// Hands out identifiers that are unique within one scope of generated code.
class NameScope {
 public:
  /// `reserved`: the target's keywords and the names the generator uses itself.
  explicit NameScope(const std::set<std::string, std::less<>>& reserved);
  /// The identifier for `name` (the same `name` always gets the same identifier): letters,
  /// digits and `_`, not starting with a digit, not reserved, not given to another name.
  const std::string& Get(std::string_view name);

 private:
  const std::set<std::string, std::less<>>& reserved_;
  std::map<std::string, std::string, std::less<>> given_;
  std::set<std::string> used_;
};

/// XML text and attribute values (`&`, `<`, `>`, `"`, `'`; control characters dropped).
std::string XmlEscape(std::string_view text);
/// The inside of a double-quoted DOT string.
std::string DotEscape(std::string_view text);

}  // namespace lr
