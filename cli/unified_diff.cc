#include "cli/unified_diff.h"

#include <algorithm>
#include <vector>

namespace lr {
namespace {

// Lines with their newline, so that a last line without one differs from the same line with it.
std::vector<std::string_view> Lines(std::string_view text) {
  std::vector<std::string_view> lines;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::size_t length = end == std::string_view::npos ? text.size() : end + 1;
    lines.push_back(text.substr(0, length));
    text.remove_prefix(length);
  }
  return lines;
}

enum class Edit { kKeep, kDelete, kInsert };

// Myers' shortest edit script between a[0, n) and b[0, m). Past `kMaxEdits` edits (a file laid
// out anew from top to bottom) the whole range is replaced: still a correct diff, found in
// bounded time and memory.
std::vector<Edit> EditScript(const std::vector<std::string_view>& a,
                             const std::vector<std::string_view>& b) {
  constexpr int kMaxEdits = 2000;
  const int n = static_cast<int>(a.size());
  const int m = static_cast<int>(b.size());
  const int max = std::min(n + m, kMaxEdits);
  const int offset = max + 1;
  std::vector<int> v(2 * max + 3, 0);
  std::vector<std::vector<int>> trace;  // v before each round d
  int found = -1;
  for (int d = 0; d <= max && found < 0; ++d) {
    trace.push_back(v);
    for (int k = -d; k <= d; k += 2) {
      const bool down = k == -d || (k != d && v[offset + k - 1] < v[offset + k + 1]);
      int x = down ? v[offset + k + 1] : v[offset + k - 1] + 1;
      int y = x - k;
      while (x < n && y < m && a[x] == b[y]) {
        ++x;
        ++y;
      }
      v[offset + k] = x;
      if (x >= n && y >= m) {
        found = d;
        break;
      }
    }
  }
  std::vector<Edit> script;
  if (found < 0) {
    script.assign(static_cast<std::size_t>(n), Edit::kDelete);
    script.insert(script.end(), static_cast<std::size_t>(m), Edit::kInsert);
    return script;
  }
  int x = n, y = m;
  for (int d = found; d >= 0; --d) {
    const std::vector<int>& before = trace[d];
    const int k = x - y;
    const bool down = k == -d || (k != d && before[offset + k - 1] < before[offset + k + 1]);
    const int previous_k = down ? k + 1 : k - 1;
    const int previous_x = d == 0 ? 0 : before[offset + previous_k];
    const int previous_y = d == 0 ? 0 : previous_x - previous_k;
    while (x > previous_x && y > previous_y) {
      script.push_back(Edit::kKeep);
      --x;
      --y;
    }
    if (d > 0) script.push_back(down ? Edit::kInsert : Edit::kDelete);
    x = previous_x;
    y = previous_y;
  }
  std::reverse(script.begin(), script.end());
  return script;
}

// `-3,2`: the first line of a range and its length; an empty range names the line before it.
std::string Range(std::size_t first, std::size_t count) {
  if (count == 1) return std::to_string(first + 1);
  return std::to_string(count == 0 ? first : first + 1) + "," + std::to_string(count);
}

void AppendLine(std::string& out, char mark, std::string_view line) {
  out += mark;
  out += line;
  if (line.empty() || line.back() != '\n') out += "\n\\ No newline at end of file\n";
}

}  // namespace

std::string UnifiedDiff(std::string_view before, std::string_view after, std::string_view old_name,
                        std::string_view new_name, std::size_t context) {
  if (before == after) return {};
  const std::vector<std::string_view> a = Lines(before);
  const std::vector<std::string_view> b = Lines(after);
  const std::vector<Edit> script = EditScript(a, b);

  // Position of each step in both texts, then the hunks: changes closer than 2 * context lines
  // share one.
  struct Step {
    Edit edit;
    std::size_t i, j;  // line index in `a` and `b` before the step
  };
  std::vector<Step> steps;
  std::size_t i = 0, j = 0;
  for (Edit edit : script) {
    steps.push_back({edit, i, j});
    if (edit != Edit::kInsert) ++i;
    if (edit != Edit::kDelete) ++j;
  }
  std::string out = "--- " + std::string(old_name) + "\n+++ " + std::string(new_name) + "\n";
  std::size_t s = 0;
  while (s < steps.size()) {
    while (s < steps.size() && steps[s].edit == Edit::kKeep) ++s;
    if (s == steps.size()) break;
    const std::size_t begin = s >= context ? s - context : 0;
    // The hunk ends `context` unchanged lines after its last change, unless another change
    // comes within 2 * context lines.
    std::size_t end = s;
    while (end < steps.size()) {
      std::size_t next = end;
      while (next < steps.size() && steps[next].edit != Edit::kKeep) ++next;
      std::size_t keep = next;
      while (keep < steps.size() && steps[keep].edit == Edit::kKeep && keep - next <= 2 * context) {
        ++keep;
      }
      if (keep < steps.size() && steps[keep].edit != Edit::kKeep && keep - next <= 2 * context) {
        end = keep;
        continue;
      }
      end = std::min(steps.size(), next + context);
      break;
    }
    std::size_t old_count = 0, new_count = 0;
    for (std::size_t t = begin; t < end; ++t) {
      old_count += steps[t].edit != Edit::kInsert;
      new_count += steps[t].edit != Edit::kDelete;
    }
    out += "@@ -" + Range(steps[begin].i, old_count) + " +" + Range(steps[begin].j, new_count) +
           " @@\n";
    for (std::size_t t = begin; t < end; ++t) {
      switch (steps[t].edit) {
        case Edit::kKeep:
          AppendLine(out, ' ', a[steps[t].i]);
          break;
        case Edit::kDelete:
          AppendLine(out, '-', a[steps[t].i]);
          break;
        case Edit::kInsert:
          AppendLine(out, '+', b[steps[t].j]);
          break;
      }
    }
    s = end;
  }
  return out;
}

}  // namespace lr
