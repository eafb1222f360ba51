#pragma once
/// A simulation trace as people read it (`lightrocks simulate`) and as JSON lines for tools
/// (`--trace FILE`, one object per executed action; docs/simulation.md gives the fields).

#include <string>

#include "sim/simulation.h"

namespace lr {

/// One line per step: time, action path, call, outcome, what the robot holds, notes.
std::string RenderTrace(const SimulationReport& report);

/// JSON lines: a header line (`"kind": "header"`), one `"step"` line per action, and an
/// `"end"` line. Numbers in SI units; deterministic.
std::string TraceJsonLines(const SimulationReport& report,
                           const std::vector<std::string>& joint_names);

}  // namespace lr
