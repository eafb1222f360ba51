#pragma once
/// The long explanations of the diagnostic codes (`lightrocks explain CODE`), embedded from
/// docs/explanations/LR*.md at build time.

#include <span>
#include <string_view>

namespace lr {

struct Explanation {
  std::string_view code;      // "LR404"
  std::string_view markdown;  // the whole file
};

std::span<const Explanation> AllExplanations();

}  // namespace lr
