#pragma once
/// The self-contained HTML report (`lightrocks report`, docs/report.md): summary, findings with
/// their source excerpts, net diagrams with drill-down, pose and motion tables with clearance
/// plots, outcome probabilities, and the execution view. A pure function: the same data gives the
/// same bytes; every string from the models is escaped.

#include <string>

#include "reports/html/report_data.h"

namespace lr::html {

std::string RenderHtmlReport(const ReportData& data);

}  // namespace lr::html
