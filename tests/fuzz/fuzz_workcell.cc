// libFuzzer target: any bytes as a workcell file beside the shipped screwing library, through
// the whole check and analysis (fuzz_models.h). The input is also the check's `--workcell`: its
// taught poses are the ones the library's models may name (LR109).
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_models.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lr::fuzz::CheckModel(lr::ast::ModelKind::kWorkcell, data, size);
  return 0;
}
