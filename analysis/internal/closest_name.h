#pragma once
// "did you mean": the candidate nearest a misspelt name; a help that proposes it carries the
// rename as its fix (fix_edits.h). Not for use outside analysis/.

#include <string>
#include <string_view>
#include <vector>

namespace lr::internal {

/// The candidate within a third of the name's length in edits (at least one edit) nearest to
/// `name`, or "" when none is that close.
std::string ClosestName(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace lr::internal
