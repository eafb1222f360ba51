#pragma once
/// `textDocument/completion`: from the current text up to the cursor, with the latest snapshot
/// for what the models declare. Exposed for the tests; RegisterCompletion registers it.

#include "lsp/features.h"

namespace lr::lsp {

/// A CompletionList (`isIncomplete` false) for params.position in params.textDocument.
Json Completion(RequestContext& context, const Json& params);

}  // namespace lr::lsp
