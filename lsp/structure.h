#pragma once
/// The structure of one document, from its current text: the outline
/// (`textDocument/documentSymbol`), folding ranges and semantic tokens. Exposed for the tests;
/// RegisterStructure (features.h) registers them.

#include <string>
#include <vector>

#include "lsp/features.h"

namespace lr::lsp {

Json DocumentSymbols(RequestContext& context, const Json& params);
Json FoldingRanges(RequestContext& context, const Json& params);
Json SemanticTokensFull(RequestContext& context, const Json& params);
Json SemanticTokensRange(RequestContext& context, const Json& params);

/// The semantic token legend: type and modifier names, indices as sent.
const std::vector<std::string>& SemanticTokenTypes();
const std::vector<std::string>& SemanticTokenModifiers();

}  // namespace lr::lsp
