#pragma once
/// Small inline SVG charts: horizontal bars (outcome probabilities, expected cycle times) and
/// the clearance of a motion along its path. Fixed sizes and number formats: same data, same
/// bytes.

#include <string>
#include <vector>

#include "reports/html/report_data.h"

namespace lr::html {

struct Bar {
  std::string label;
  double value = 0;
  std::string text;       // shown after the bar ("0.97", "12.4 s")
  std::string css_class;  // "ok", "fail", "other"
};

/// Bars scaled to `max_value` (the largest value when 0).
std::string BarChartSvg(const std::vector<Bar>& bars, double max_value = 0);

/// Clearance (mm) over the fraction of the path (by joint-space length), both axes with ticks
/// and units, the configured minimum as a labelled dashed line and collisions as red marks.
std::string ClearancePlotSvg(const std::vector<ClearancePoint>& profile, double min_clearance);

}  // namespace lr::html
