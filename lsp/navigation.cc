// Go to definition, find references, rename and hover (being written).
#include "lsp/features.h"

namespace lr::lsp {

void RegisterNavigation(FeatureTable&) {}

}  // namespace lr::lsp
