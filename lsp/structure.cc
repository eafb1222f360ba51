// Outline, folding and semantic tokens (being written).
#include "lsp/features.h"

namespace lr::lsp {

void RegisterStructure(FeatureTable&) {}

}  // namespace lr::lsp
