#pragma once
/// What the kinematic cell says about one taught pose, for hovers: reachable or not (and why),
/// collision-free or not, the joints, and the joints near their limits. The cell of a workcell
/// is built on the first hover of one of its poses and kept while the workcell's text stays the
/// same; a pose is solved once per cell.

#include <string>
#include <vector>

#include "lsp/workspace.h"

namespace lr::lsp {

/// Markdown lines about `pose` of the workcell in snapshot file `file_index`; empty when the
/// robot cannot be read (the check's LR610 says why).
std::string PoseVerdict(const Snapshot& snapshot, std::size_t file_index, const std::string& pose,
                        const std::vector<std::string>& roots);

}  // namespace lr::lsp
