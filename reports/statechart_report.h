#pragma once
/// The statechart IR as JSON or Graphviz DOT (`lightrocks statechart`).

#include <string>

#include "analysis/statechart.h"

namespace lr {

std::string StatechartJson(const Statechart& chart, const SourceManager& sources);
std::string StatechartDot(const Statechart& chart);

}  // namespace lr
