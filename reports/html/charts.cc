#include "reports/html/charts.h"

#include <algorithm>

#include "reports/html/html_writer.h"

namespace lr::html {

std::string BarChartSvg(const std::vector<Bar>& bars, double max_value) {
  constexpr double kLabelWidth = 190, kBarWidth = 260, kRow = 20, kTextWidth = 90;
  if (max_value <= 0) {
    for (const Bar& bar : bars) max_value = std::max(max_value, bar.value);
  }
  if (max_value <= 0) max_value = 1;
  const double height = kRow * static_cast<double>(bars.size()) + 4;
  const double width = kLabelWidth + kBarWidth + kTextWidth;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart bars\" width=\"" +
                    Number(width) + "\" height=\"" + Number(height) + "\" viewBox=\"0 0 " +
                    Number(width) + " " + Number(height) + "\">";
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const Bar& bar = bars[i];
    const double y = kRow * static_cast<double>(i) + 2;
    const double length = kBarWidth * std::clamp(bar.value / max_value, 0.0, 1.0);
    svg += "<text x=\"" + Number(kLabelWidth - 6) + "\" y=\"" + Number(y + 13) +
           "\" text-anchor=\"end\">" + Escape(bar.label) + "</text>";
    svg += "<rect class=\"bar " + Escape(bar.css_class) + "\" x=\"" + Number(kLabelWidth) +
           "\" y=\"" + Number(y + 2) + "\" width=\"" + Number(std::max(length, 0.5)) +
           "\" height=\"" + Number(kRow - 6) + "\"><title>" + Escape(bar.label + ": " + bar.text) +
           "</title></rect>";
    svg += "<text x=\"" + Number(kLabelWidth + length + 4) + "\" y=\"" + Number(y + 13) + "\">" +
           Escape(bar.text) + "</text>";
  }
  return svg + "</svg>";
}

std::string ClearancePlotSvg(const std::vector<ClearancePoint>& profile, double min_clearance) {
  constexpr double kWidth = 180, kHeight = 48, kLeft = 30, kBottom = 12;
  double top = min_clearance * 2;
  for (const ClearancePoint& p : profile) top = std::max(top, p.distance);
  top = std::max(top, 1e-3);
  const double plot_w = kWidth - kLeft - 2, plot_h = kHeight - kBottom - 4;
  auto x = [&](double f) { return kLeft + plot_w * std::clamp(f, 0.0, 1.0); };
  auto y = [&](double d) { return 4 + plot_h * (1 - std::clamp(d / top, 0.0, 1.0)); };
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart clearance\" width=\"" +
                    Number(kWidth) + "\" height=\"" + Number(kHeight) + "\" viewBox=\"0 0 " +
                    Number(kWidth) + " " + Number(kHeight) + "\">";
  svg += "<rect class=\"frame\" x=\"" + Number(kLeft) + "\" y=\"4\" width=\"" + Number(plot_w) +
         "\" height=\"" + Number(plot_h) + "\"/>";
  svg += "<text class=\"axis\" x=\"" + Number(kLeft - 3) + "\" y=\"11\" text-anchor=\"end\">" +
         Number(top * 1000, 0) + "</text>";
  svg += "<text class=\"axis\" x=\"" + Number(kLeft - 3) + "\" y=\"" + Number(4 + plot_h) +
         "\" text-anchor=\"end\">0</text>";
  svg += "<text class=\"axis\" x=\"" + Number(kLeft + plot_w / 2) + "\" y=\"" +
         Number(kHeight - 1) + "\" text-anchor=\"middle\">mm along the path</text>";
  svg += "<line class=\"minimum\" x1=\"" + Number(kLeft) + "\" x2=\"" + Number(kLeft + plot_w) +
         "\" y1=\"" + Number(y(min_clearance)) + "\" y2=\"" + Number(y(min_clearance)) + "\"/>";
  std::string points;
  for (const ClearancePoint& p : profile) {
    if (!points.empty()) points += ' ';
    points += Number(x(p.fraction), 2) + "," + Number(y(p.distance), 2);
  }
  svg += "<polyline class=\"profile\" points=\"" + points + "\"/>";
  for (const ClearancePoint& p : profile) {
    if (!p.collision) continue;
    svg += "<circle class=\"collision\" cx=\"" + Number(x(p.fraction), 2) + "\" cy=\"" +
           Number(y(0), 2) + "\" r=\"2\"/>";
  }
  return svg + "</svg>";
}

}  // namespace lr::html
