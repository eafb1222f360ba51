#pragma once
/// The page's stylesheet and script, inlined into every report (no network, no files).

#include <string_view>

namespace lr::html {

std::string_view PageStyle();
/// Drill-down between diagrams, and the execution view's slider, play button and highlighting.
/// It reads `LR_TRACES` (execution_view.h) and honours `#net-K` and the test hook
/// `#test-step=N[&trace=T]` (docs/report.md).
std::string_view PageScript();

}  // namespace lr::html
