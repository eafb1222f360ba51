// libFuzzer target: any bytes as `lightrocks.toml` (pipeline/config.h), read from memory. A
// configuration that is accepted holds what the header promises.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "pipeline/config.h"
#include "tests/fuzz/fuzz_invariants.h"

namespace {

void CheckThresholds(const lr::Thresholds& t) {
  using lr::fuzz::Require;
  if (t.min_success_probability) {
    Require(*t.min_success_probability >= 0 && *t.min_success_probability <= 1,
            "min_success_probability is in [0, 1]");
  }
  Require(t.max_expected_cycle_time.has_value() == t.max_expected_cycle_seconds.has_value(),
          "a cycle time has its seconds");
  if (t.max_expected_cycle_seconds) {
    Require(std::isfinite(*t.max_expected_cycle_seconds) && *t.max_expected_cycle_seconds >= 0,
            "max_expected_cycle_time is a finite duration of zero or more");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string error;
  const auto config = lr::ParseConfig(
      "/lightrocks-fuzz/lightrocks.toml",
      std::string_view(reinterpret_cast<const char*>(data), size), error);
  if (!config) {
    lr::fuzz::Require(!error.empty() && error.find('\n') == std::string::npos,
                      "a refused configuration says why in one line");
    return 0;
  }
  CheckThresholds(config->thresholds);
  for (const auto& [process, thresholds] : config->process_thresholds) CheckThresholds(thresholds);
  return 0;
}
