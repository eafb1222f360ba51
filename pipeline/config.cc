#include "pipeline/config.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <toml++/toml.h>

#include "frontend/units.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

std::optional<Severity> ParseSeverity(std::string_view text, bool& ok) {
  ok = true;
  if (text == "error") return Severity::kError;
  if (text == "warning") return Severity::kWarning;
  if (text == "note") return Severity::kNote;
  if (text != "off") ok = false;
  return std::nullopt;
}

bool ReadThresholds(const toml::table& table, Thresholds& out, std::string& error) {
  if (auto value = table["min_success_probability"]) {
    auto number = value.value<double>();
    if (!number || !(*number >= 0 && *number <= 1)) {  // NaN too: TOML has `nan`
      error = "`min_success_probability` must be a number in [0, 1]";
      return false;
    }
    out.min_success_probability = *number;
  }
  if (auto value = table["max_expected_cycle_time"]) {
    auto text = value.value<std::string>();
    if (!text) {
      error = "`max_expected_cycle_time` must be a duration string such as \"10 s\"";
      return false;
    }
    // A number, optional white space, and a unit of time, as in a model.
    std::size_t used = 0;
    double number = 0;
    try {
      number = std::stod(*text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    std::string unit = text->substr(used);
    unit.erase(0, unit.find_first_not_of(' '));
    const Unit* found = used > 0 ? FindUnit(unit) : nullptr;
    // strtod reads "nan" and "inf" too: a gate needs a finite time.
    if (found == nullptr || found->dimension != Dimension::Of(0, 0, 1, 0) ||
        !std::isfinite(number) || number < 0) {
      error = "`max_expected_cycle_time` must be a duration such as \"10 s\" or \"500 ms\", not \"" +
              *text + "\"";
      return false;
    }
    out.max_expected_cycle_time = *text;
    out.max_expected_cycle_seconds = number * found->to_si;
  }
  if (const toml::array* list = table["success_outcomes"].as_array()) {
    for (const auto& item : *list) {
      auto text = item.value<std::string>();
      if (!text) {
        error = "`success_outcomes` must be a list of outcome names";
        return false;
      }
      out.success_outcomes.push_back(*text);
    }
  }
  return true;
}

// A duration such as "10 s" or "500 ms" in seconds; nullopt when `text` is none.
std::optional<double> ParseDuration(const std::string& text) {
  std::size_t used = 0;
  double number = 0;
  try {
    number = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::string unit = text.substr(used);
  unit.erase(0, unit.find_first_not_of(' '));
  const Unit* found = FindUnit(unit);
  if (found == nullptr || found->dimension != Dimension::Of(0, 0, 1, 0) || !std::isfinite(number) ||
      number < 0) {
    return std::nullopt;
  }
  return number * found->to_si;
}

bool ReadDiffThresholds(const toml::table& table, DiffThresholds& out, std::string& error) {
  if (auto value = table["max_success_probability_drop"]) {
    auto number = value.value<double>();
    if (!number || !(*number >= 0 && *number <= 1)) {
      error = "`[diff] max_success_probability_drop` must be a number in [0, 1]";
      return false;
    }
    out.max_success_probability_drop = *number;
  }
  if (auto value = table["max_cycle_time_growth"]) {
    // A fraction (0.05), or a percentage written as a string ("5 %").
    std::optional<double> fraction = value.value<double>();
    if (const auto text = value.value<std::string>()) {
      std::size_t used = 0;
      try {
        const double percent = std::stod(*text, &used);
        std::string rest = text->substr(used);
        rest.erase(0, rest.find_first_not_of(' '));
        if (rest == "%") fraction = percent / 100;
      } catch (const std::exception&) {
      }
    }
    if (!fraction || !std::isfinite(*fraction) || *fraction < 0) {
      error = "`[diff] max_cycle_time_growth` must be a fraction such as 0.05 or a percentage "
              "such as \"5 %\"";
      return false;
    }
    out.max_cycle_time_growth = *fraction;
  }
  if (auto value = table["max_cycle_time_increase"]) {
    const auto text = value.value<std::string>();
    const std::optional<double> seconds = text ? ParseDuration(*text) : std::nullopt;
    if (!seconds) {
      error = "`[diff] max_cycle_time_increase` must be a duration such as \"2 s\" or \"500 ms\"";
      return false;
    }
    out.max_cycle_time_increase = *seconds;
  }
  return true;
}

}  // namespace

std::optional<Config> LoadConfig(const std::string& explicit_path, std::string& error) {
  fs::path file;
  if (!explicit_path.empty()) {
    file = explicit_path;
    if (!fs::is_regular_file(file)) {
      error = "configuration `" + explicit_path + "` does not exist";
      return std::nullopt;
    }
  } else {
    std::error_code ec;
    for (fs::path dir = fs::current_path(ec); !dir.empty(); dir = dir.parent_path()) {
      if (fs::is_regular_file(dir / "lightrocks.toml", ec)) {
        file = dir / "lightrocks.toml";
        break;
      }
      if (dir == dir.parent_path()) break;
    }
    if (file.empty()) return Config{};
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    error = "cannot read `" + file.string() + "`";
    return std::nullopt;
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return ParseConfig(file.string(), text, error);
}

namespace {

// The configuration in `text`; `error` may quote the text, line breaks and all.
std::optional<Config> Parse(const std::string& path, std::string_view text, std::string& error) {
  const fs::path file = path;
  Config config;
  config.path = file.string();
  toml::table table;
  try {
    table = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    error = "cannot read `" + file.string() + "`: " + std::string(e.description()) + " (line " +
            std::to_string(e.source().begin.line) + ")";
    return std::nullopt;
  }
  // Paths are written relative to the configuration file; keep them short when it is in the
  // working directory.
  const fs::path base = file.parent_path();
  std::error_code cwd_error;
  const fs::path cwd = fs::current_path(cwd_error);
  auto resolve = [&](const std::string& path) {
    const fs::path joined = (base.empty() ? fs::path(path) : base / path).lexically_normal();
    const fs::path relative = joined.lexically_relative(cwd);
    if (joined.is_absolute() && !relative.empty() && relative.begin()->string() != "..") {
      return relative.generic_string();
    }
    return joined.generic_string();
  };
  auto read_list = [&](std::string_view key, std::vector<std::string>& out) {
    if (!table.contains(key)) return true;
    const toml::array* list = table[key].as_array();
    if (list == nullptr) {
      error = "`" + std::string(key) + "` in `" + file.string() + "` must be a list of paths";
      return false;
    }
    for (const auto& item : *list) {
      auto text = item.value<std::string>();
      if (!text) {
        error = "`" + std::string(key) + "` in `" + file.string() + "` must be a list of paths";
        return false;
      }
      out.push_back(resolve(*text));
    }
    return true;
  };
  if (!read_list("roots", config.roots) || !read_list("exclude", config.exclude)) {
    return std::nullopt;
  }
  if (const toml::table* severity = table["severity"].as_table()) {
    for (const auto& [key, value] : *severity) {
      const auto code = ParseCode(key.str());
      auto text = value.value<std::string>();
      bool ok = false;
      std::optional<Severity> level;
      if (text) level = ParseSeverity(*text, ok);
      if (!code || !ok) {
        error = "`[severity] " + std::string(key.str()) + "` in `" + file.string() +
                "`: expected a code such as LR409 and one of \"error\", \"warning\", \"note\", "
                "\"off\"";
        return std::nullopt;
      }
      config.severity[*code] = level;
    }
  }
  if (const toml::table* thresholds = table["thresholds"].as_table()) {
    if (!ReadThresholds(*thresholds, config.thresholds, error)) return std::nullopt;
    for (const auto& [key, value] : *thresholds) {
      if (const toml::table* process = value.as_table()) {
        Thresholds specific;
        if (!ReadThresholds(*process, specific, error)) return std::nullopt;
        config.process_thresholds[std::string(key.str())] = specific;
      }
    }
  }
  if (const toml::table* diff = table["diff"].as_table()) {
    if (!ReadDiffThresholds(*diff, config.diff, error)) return std::nullopt;
    for (const auto& [key, value] : *diff) {
      if (const toml::table* net = value.as_table()) {
        DiffThresholds specific;
        if (!ReadDiffThresholds(*net, specific, error)) return std::nullopt;
        config.net_diff[std::string(key.str())] = specific;
      }
    }
  }
  return config;
}

// Control characters as escapes, so that a message quoting a key, a value or toml++'s view of
// the text stays on one line.
std::string OneLine(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\x%02x", static_cast<unsigned char>(c));
      out += escape;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::optional<Config> ParseConfig(const std::string& path, std::string_view text,
                                  std::string& error) {
  std::optional<Config> config = Parse(path, text, error);
  if (!config) error = OneLine(error);
  return config;
}

}  // namespace lr
