#pragma once
/// The words and tables of `verify` and `simulate`: the typed rows of a VerifyReport
/// (verification/verify.h) and SimulationReport (sim/simulation.h) turned into the text the
/// command line prints, the JSON it writes (docs/json-format.md) and the report page shows.
/// The one place a verdict becomes words.

#include <string>
#include <string_view>
#include <vector>

#include "sim/simulation.h"
#include "verification/verify.h"

namespace lr {

/// "ok", "warning", "unreachable", "outside joint limits", "collides".
std::string_view PoseVerdictText(PoseVerdict verdict);
/// "taught joints", "SRDF group state", "IK near (…) deg", "IK from `home`", "IK from zero
/// joints"; empty when no configuration was found.
std::string SolvedFromText(const PoseRow& row);
/// The row's configuration in degrees, "(0.0, 30.0, …) deg" (0.1°); empty when there is none.
std::string JointsText(const PoseRow& row);
/// "a – b", empty when not measured.
std::string ClosestText(const PoseRow& row);

/// "ptp", "lin", "compliant".
std::string_view MotionKindText(MotionKind kind);
/// "ok", "collides", "stopped by …", "collides (detour found)", "no path", "singular", "leaves
/// workspace", "not checked: …".
std::string MotionVerdictText(const MotionRow& row);

/// The pose and motion tables in Markdown-like text.
std::string RenderVerifyTables(const VerifyReport& report);
/// The cycle-time and exploration table, in the style of RenderVerifyTables.
std::string RenderSimulationTable(const std::vector<SimulationReport>& reports);

}  // namespace lr
