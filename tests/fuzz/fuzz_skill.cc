// libFuzzer target: any bytes as a skill file beside the shipped screwing library, through
// the whole check and analysis (fuzz_models.h).
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_models.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lr::fuzz::CheckModel(lr::ast::ModelKind::kSkill, data, size);
  return 0;
}
