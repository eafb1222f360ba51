#pragma once
/// The execution view: a replay of simulation traces with a step slider and a play button. The
/// steps travel as a JSON literal in a script (page_script.cc draws them); the workcell's fixed
/// obstacles are drawn here once, in a top (x–y) and a side (x–z) projection.

#include <string>
#include <vector>

#include "reports/html/html_writer.h"
#include "reports/html/report_data.h"

namespace lr::html {

/// The projection of a body's box onto the x–y (`top`) or x–z plane as an SVG path in mm, the
/// convex hull of its projected corners; y (or z) points up on the page.
std::string ProjectedPath(const Body& body, bool top);

/// The `<section id="execution">` of the page (its diagrams are copies of `nets` with `x` ids).
void WriteExecutionView(HtmlWriter& out, const std::vector<Trace>& traces,
                        const std::vector<NetGraph>& nets);

/// `LR_TRACES = [...]`: the steps of every trace for the page's script.
std::string TraceDataScript(const std::vector<Trace>& traces);

}  // namespace lr::html
