#include "reports/html/charts.h"

#include <algorithm>
#include <cmath>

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

namespace {

// The step of at most five axis divisions over [0, top]: 1, 2 or 5 times a power of ten.
double NiceStep(double top) {
  const double raw = top / 5;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10 * power;
}

std::string SvgText(double x, double y, const std::string& cls, const std::string& anchor,
                 const std::string& text, const std::string& extra = {}) {
  return "<text class=\"" + cls + "\" x=\"" + Number(x, 1) + "\" y=\"" + Number(y, 1) +
         "\" text-anchor=\"" + anchor + "\"" + extra + ">" + Escape(text) + "</text>";
}

std::string SvgLine(double x1, double y1, double x2, double y2, const std::string& cls) {
  return "<line class=\"" + cls + "\" x1=\"" + Number(x1, 2) + "\" y1=\"" + Number(y1, 2) +
         "\" x2=\"" + Number(x2, 2) + "\" y2=\"" + Number(y2, 2) + "\"/>";
}

}  // namespace

std::string ClearancePlotSvg(const std::vector<ClearancePoint>& profile, double min_clearance) {
  // The minimum's label sits right of the plot, where the profile never runs over it.
  constexpr double kWidth = 420, kHeight = 160, kLeft = 52, kRight = 62, kTop = 10,
                   kBottom = 38;
  // The clearance axis in mm, from 0 to a round value above the profile and the minimum.
  double top_mm = min_clearance * 2000;
  for (const ClearancePoint& p : profile) top_mm = std::max(top_mm, p.distance * 1000);
  top_mm = std::max(top_mm, 1.0);
  const double step = NiceStep(top_mm);
  top_mm = std::ceil(top_mm / step - 1e-9) * step;
  const int digits = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  auto x = [&](double f) { return kLeft + plot_w * std::clamp(f, 0.0, 1.0); };
  auto y = [&](double metres) {
    return kTop + plot_h * (1 - std::clamp(metres * 1000 / top_mm, 0.0, 1.0));
  };
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart clearance\" width=\"" +
                    Number(kWidth) + "\" height=\"" + Number(kHeight) + "\" viewBox=\"0 0 " +
                    Number(kWidth) + " " + Number(kHeight) + "\">";
  svg += "<rect class=\"frame\" x=\"" + Number(kLeft) + "\" y=\"" + Number(kTop) +
         "\" width=\"" + Number(plot_w) + "\" height=\"" + Number(plot_h) + "\"/>";
  // Clearance ticks with a grid line each, and the axis title.
  for (int k = 0; k * step <= top_mm + 1e-9; ++k) {
    const double mm = k * step;
    const double at = y(mm / 1000);
    svg += SvgLine(kLeft - 4, at, kLeft, at, "tick y");
    if (k > 0) svg += SvgLine(kLeft, at, kLeft + plot_w, at, "grid");
    svg += SvgText(kLeft - 6, at + 3.5, "tick-label y", "end", Number(mm, digits));
  }
  const double middle_y = kTop + plot_h / 2;
  svg += SvgText(12, middle_y, "axis-title y", "middle", "clearance (mm)",
              " transform=\"rotate(-90 12 " + Number(middle_y, 1) + ")\"");
  // Ticks along the path, in per cent of its joint-space length.
  for (int k = 0; k <= 4; ++k) {
    const double at = x(k / 4.0);
    svg += SvgLine(at, kTop + plot_h, at, kTop + plot_h + 4, "tick x");
    svg += SvgText(at, kTop + plot_h + 14, "tick-label x", "middle", std::to_string(25 * k) + "%");
  }
  svg += SvgText(kLeft + plot_w / 2, kHeight - 4, "axis-title x", "middle",
              "along the path (% of its joint-space length)");
  // The configured minimum, labelled.
  const double minimum_y = y(min_clearance);
  svg += SvgLine(kLeft, minimum_y, kLeft + plot_w, minimum_y, "minimum");
  svg += SvgText(kLeft + plot_w + 4, minimum_y + 3.5, "minimum-label", "start",
                 "min " + Number(min_clearance * 1000, 1) + " mm");
  std::string points;
  for (const ClearancePoint& p : profile) {
    if (!points.empty()) points += ' ';
    points += Number(x(p.fraction), 2) + "," + Number(y(p.distance), 2);
  }
  svg += "<polyline class=\"profile\" points=\"" + points + "\"/>";
  for (const ClearancePoint& p : profile) {
    if (!p.collision) continue;
    svg += "<circle class=\"collision\" cx=\"" + Number(x(p.fraction), 2) + "\" cy=\"" +
           Number(y(0), 2) + "\" r=\"3\"/>";
  }
  return svg + "</svg>";
}

}  // namespace lr::html
