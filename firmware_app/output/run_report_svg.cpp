#include "firmware_app/output/run_report_svg.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <locale>
#include <sstream>

namespace deckloc::app::report {
namespace {

// Layout constants of the plot frame, pixels.
constexpr double kTickLength = 5.0;
constexpr double kTickLabelGap = 4.0;
constexpr double kFontSize = 12.0;
constexpr double kAxisLabelOffset = 36.0;
constexpr double kYAxisLabelOffset = 54.0;
constexpr double kLegendRowHeight = 16.0;
constexpr double kLegendSwatch = 22.0;
constexpr double kLegendWidth = 250.0;
constexpr int kTargetTicks = 6;

std::string num(double v) { return format_number(v, 1); }

// Decimals enough to tell neighbouring ticks apart.
int tick_decimals(const std::vector<double>& ticks) {
  if (ticks.size() < 2) return 2;
  const double step = std::abs(ticks[1] - ticks[0]);
  if (step <= 0.0) return 2;
  return std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
}

}  // namespace

std::string escape_xml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string format_number(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;
  std::ostringstream text;
  text.imbue(std::locale::classic());
  text << std::fixed << std::setprecision(decimals) << value;
  return text.str();
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || target < 1 || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

AxisRange padded_range(double lo, double hi, double fraction, double min_half, std::string label) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) lo = hi = 0.0;
  const double pad = (hi - lo) * fraction;
  lo -= pad;
  hi += pad;
  if (hi - lo < 2.0 * min_half) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - min_half;
    hi = mid + min_half;
  }
  return {lo, hi, std::move(label)};
}

SvgPlot::SvgPlot(std::string id, Size size, AxisRange x, AxisRange y)
    : size_(size), x_(std::move(x)), y_(std::move(y)), clip_id_("clip-" + std::move(id)) {}

double SvgPlot::px(double x) const {
  return plot_left() + (x - x_.lo) / (x_.hi - x_.lo) * (plot_right() - plot_left());
}

double SvgPlot::py(double y) const {
  return plot_bottom() - (y - y_.lo) / (y_.hi - y_.lo) * (plot_bottom() - plot_top());
}

void SvgPlot::polyline(const std::vector<std::pair<double, double>>& points,
                       const std::string& colour, double stroke_width, bool dashed,
                       double opacity) {
  if (points.empty()) return;
  std::string coords;
  for (const auto& [x, y] : points) coords += num(px(x)) + "," + num(py(y)) + " ";
  body_ += "<polyline class=\"data\" clip-path=\"url(#" + clip_id_ + ")\" fill=\"none\" stroke=\"" +
           colour + "\" stroke-width=\"" + format_number(stroke_width, 1) + "\" stroke-opacity=\"" +
           format_number(opacity, 2) + "\" stroke-linejoin=\"round\"" +
           (dashed ? " stroke-dasharray=\"6 4\"" : "") + " points=\"" + coords + "\"/>\n";
}

void SvgPlot::rect(double x0, double y0, double x1, double y1, const std::string& colour,
                   double opacity, const std::string& tooltip) {
  const double left = std::min(px(x0), px(x1)), right = std::max(px(x0), px(x1));
  const double top = std::min(py(y0), py(y1)), bottom = std::max(py(y0), py(y1));
  body_ += "<rect class=\"data\" clip-path=\"url(#" + clip_id_ + ")\" x=\"" + num(left) +
           "\" y=\"" + num(top) + "\" width=\"" + num(std::max(right - left, 0.5)) +
           "\" height=\"" + num(bottom - top) + "\" fill=\"" + colour + "\" fill-opacity=\"" +
           format_number(opacity, 2) + "\">";
  if (!tooltip.empty()) body_ += "<title>" + escape_xml(tooltip) + "</title>";
  body_ += "</rect>\n";
}

void SvgPlot::vertical_marker(double x, const std::string& colour, const std::string& label,
                              int label_row) {
  body_ += "<line class=\"data\" x1=\"" + num(px(x)) + "\" x2=\"" + num(px(x)) + "\" y1=\"" +
           num(plot_top()) + "\" y2=\"" + num(plot_bottom()) + "\" stroke=\"" + colour +
           "\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/>\n";
  body_ += "<text x=\"" + num(px(x) + kTickLabelGap) + "\" y=\"" +
           num(plot_top() + kFontSize * (1 + label_row)) + "\" fill=\"" + colour + "\">" + escape_xml(label) +
           "</text>\n";
}

void SvgPlot::text(double x, double y, const std::string& text, const std::string& anchor) {
  body_ += "<text x=\"" + num(px(x)) + "\" y=\"" + num(py(y)) + "\" text-anchor=\"" + anchor +
           "\">" + escape_xml(text) + "</text>\n";
}

std::string SvgPlot::render() const {
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << size_.width << "\" height=\""
    << size_.height << "\" viewBox=\"0 0 " << size_.width << ' ' << size_.height
    << "\" font-family=\"sans-serif\" font-size=\"" << kFontSize << "\">\n";
  s << "<defs><clipPath id=\"" << clip_id_ << "\"><rect x=\"" << num(plot_left()) << "\" y=\""
    << num(plot_top()) << "\" width=\"" << num(plot_right() - plot_left()) << "\" height=\""
    << num(plot_bottom() - plot_top()) << "\"/></clipPath></defs>\n";
  s << "<rect x=\"" << num(plot_left()) << "\" y=\"" << num(plot_top()) << "\" width=\""
    << num(plot_right() - plot_left()) << "\" height=\"" << num(plot_bottom() - plot_top())
    << "\" fill=\"#fff\" stroke=\"#444\"/>\n";
  // X ticks and grid.
  const std::vector<double> xt = nice_ticks(x_.lo, x_.hi, kTargetTicks);
  const int xd = tick_decimals(xt);
  for (const double t : xt) {
    s << "<line x1=\"" << num(px(t)) << "\" x2=\"" << num(px(t)) << "\" y1=\"" << num(plot_top())
      << "\" y2=\"" << num(plot_bottom() + kTickLength) << "\" stroke=\"#ddd\"/>\n";
    s << "<text x=\"" << num(px(t)) << "\" y=\"" << num(plot_bottom() + kTickLength + kFontSize)
      << "\" text-anchor=\"middle\">" << format_number(t, xd) << "</text>\n";
  }
  // Y ticks (or category names) and grid.
  if (y_categories_.empty()) {
    const std::vector<double> yt = nice_ticks(y_.lo, y_.hi, kTargetTicks);
    const int yd = tick_decimals(yt);
    for (const double t : yt) {
      s << "<line x1=\"" << num(plot_left() - kTickLength) << "\" x2=\"" << num(plot_right())
        << "\" y1=\"" << num(py(t)) << "\" y2=\"" << num(py(t)) << "\" stroke=\"#ddd\"/>\n";
      s << "<text x=\"" << num(plot_left() - kTickLength - kTickLabelGap) << "\" y=\""
        << num(py(t) + kFontSize / 3) << "\" text-anchor=\"end\">" << format_number(t, yd)
        << "</text>\n";
    }
  } else {
    for (const auto& [value, name] : y_categories_) {
      s << "<text x=\"" << num(plot_left() - kTickLabelGap) << "\" y=\""
        << num(py(value) + kFontSize / 3) << "\" text-anchor=\"end\">" << escape_xml(name)
        << "</text>\n";
    }
  }
  s << body_;
  // Axis labels.
  s << "<text x=\"" << num(0.5 * (plot_left() + plot_right())) << "\" y=\""
    << num(plot_bottom() + kAxisLabelOffset) << "\" text-anchor=\"middle\">"
    << escape_xml(x_.label) << "</text>\n";
  if (!y_.label.empty()) {
    const double cx = plot_left() - kYAxisLabelOffset, cy = 0.5 * (plot_top() + plot_bottom());
    s << "<text x=\"" << num(cx) << "\" y=\"" << num(cy) << "\" text-anchor=\"middle\" "
      << "transform=\"rotate(-90 " << num(cx) << ' ' << num(cy) << ")\">" << escape_xml(y_.label)
      << "</text>\n";
  }
  // Legend, top right inside the plot, on a translucent white box.
  if (!legend_.empty()) {
    const double width = size_.legend_outside ? kOutsideLegendWidth - 2 * kTickLabelGap : kLegendWidth;
    const double x0 = size_.legend_outside ? plot_right() + 2 * kTickLabelGap
                                           : plot_right() - kLegendWidth - kTickLabelGap;
    const double y0 = plot_top() + (size_.legend_outside ? 0.0 : kTickLabelGap);
    s << "<rect x=\"" << num(x0) << "\" y=\"" << num(y0) << "\" width=\"" << num(width)
      << "\" height=\"" << num(kLegendRowHeight * legend_.size() + kTickLabelGap)
      << "\" fill=\"#fff\" fill-opacity=\"0.85\" stroke=\"#999\"/>\n";
    for (std::size_t i = 0; i < legend_.size(); ++i) {
      const LegendEntry& e = legend_[i];
      const double y = y0 + kLegendRowHeight * (i + 0.5) + kTickLabelGap / 2;
      if (e.band) {
        s << "<rect x=\"" << num(x0 + kTickLabelGap) << "\" y=\"" << num(y - 5) << "\" width=\""
          << num(kLegendSwatch) << "\" height=\"10\" fill=\"" << e.colour
          << "\" fill-opacity=\"0.35\"/>\n";
      } else {
        s << "<line x1=\"" << num(x0 + kTickLabelGap) << "\" x2=\""
          << num(x0 + kTickLabelGap + kLegendSwatch) << "\" y1=\"" << num(y) << "\" y2=\""
          << num(y) << "\" stroke=\"" << e.colour << "\" stroke-width=\"2.5\""
          << (e.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
      }
      s << "<text x=\"" << num(x0 + 2 * kTickLabelGap + kLegendSwatch) << "\" y=\""
        << num(y + kFontSize / 3) << "\">" << escape_xml(e.label) << "</text>\n";
    }
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace deckloc::app::report
