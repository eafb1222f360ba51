#pragma once
/// The group states of the robot's SRDF as taught poses for LR109. `verify` makes every
/// `<group_state>` of the SRDF a workcell names (`robot … srdf "…"`) a taught joint pose
/// (docs/verification.md); `check --workcell` must know those names too, or a model's `@home`
/// that the SRDF teaches is LR109 while `verify` uses the state. Only the names are read here,
/// with the rules of the verification's SRDF reader (verification/srdf.cc): same path, overlays
/// and size limit, direct children of `<robot>`, a non-empty `name`. No robot model is needed.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "frontend/ast.h"
#include "frontend/overlays.h"
#include "frontend/source.h"

namespace lr {

/// The names of the `<group_state>`s in SRDF text, in document order (a name twice: once);
/// none when the text is not well-formed XML or has no `<robot>` element.
std::vector<std::string> SrdfGroupStateNames(std::string_view text);

/// Adds the group states of the SRDF that the robot of `workcell` names (the last `robot` line,
/// as `verify` takes it; `srdf "…"` relative to the folder of `workcell_path`, an overlay standing
/// in for the file) to `poses`, each at the `srdf "…"` string of the robot line. A workcell `pose`
/// of the same name keeps its place. An SRDF that cannot be read, is too big or is not XML adds
/// nothing: `verify` reports it (LR610).
void AddSrdfGroupStates(const ast::Workcell& workcell, const std::string& workcell_path,
                        const SourceOverlays* overlays, std::map<std::string, Span>& poses);

}  // namespace lr
