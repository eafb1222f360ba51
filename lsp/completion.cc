// Completion (being written).
#include "lsp/features.h"

namespace lr::lsp {

void RegisterCompletion(FeatureTable&) {}

}  // namespace lr::lsp
