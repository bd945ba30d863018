#pragma once
// The drawing kit of report.html: XML escaping and a plot frame (linear axes with ticks, units and
// a legend) that emits inline SVG. No JavaScript and no external resources, so the report opens the
// same in any browser, offline. Every element that shows data carries class="data", so a test can
// tell a drawn plot from an empty frame.
#include <string>
#include <utility>
#include <vector>

namespace deckloc::app::report {

// Escapes &, <, >, " and ' for HTML/SVG text and attribute values.
std::string escape_xml(const std::string& text);

// A number with `decimals` fixed decimals, classic locale, no "-0".
std::string format_number(double value, int decimals);

// Tick positions covering [lo, hi] with a 1/2/5 x 10^k step, about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target);

struct AxisRange {
  double lo = 0.0;
  double hi = 1.0;
  std::string label;  // with its unit, e.g. "time [s]"
};

// Widens [lo, hi] by `fraction` of its span on both sides; an empty span becomes +-`min_half`.
AxisRange padded_range(double lo, double hi, double fraction, double min_half, std::string label);

struct LegendEntry {
  std::string label;
  std::string colour;
  bool dashed = false;
  bool band = false;  // a filled swatch (for shaded intervals) instead of a line
};

// One plot area: maps data coordinates to pixels and collects SVG elements drawn in it.
class SvgPlot {
 public:
  struct Size {
    int width = 900;
    int height = 320;
    int margin_left = 70;
    int margin_right = 20;
    int margin_top = 16;
    int margin_bottom = 50;
    // Legend right of the plot area (needs margin_right >= kOutsideLegendWidth) rather than over
    // its top-right corner, for plots whose lines fill the whole area.
    bool legend_outside = false;
  };
  static constexpr int kOutsideLegendWidth = 170;

  // `id` must be unique in the document (it names the plot's clip path).
  SvgPlot(std::string id, Size size, AxisRange x, AxisRange y);

  double px(double x) const;
  double py(double y) const;
  double plot_left() const { return size_.margin_left; }
  double plot_right() const { return size_.width - size_.margin_right; }
  double plot_top() const { return size_.margin_top; }
  double plot_bottom() const { return size_.height - size_.margin_bottom; }

  // A polyline through (x, y) points; points outside the ranges are clipped by the plot's clip path.
  void polyline(const std::vector<std::pair<double, double>>& points, const std::string& colour,
                double stroke_width, bool dashed = false, double opacity = 1.0);
  // A rectangle in data coordinates with an optional tooltip (<title>).
  void rect(double x0, double y0, double x1, double y1, const std::string& colour, double opacity,
            const std::string& tooltip = {});
  // A vertical line across the plot at data x, labelled at the top in text row `label_row` (0 the
  // first), so markers of two series at similar x keep their labels apart.
  void vertical_marker(double x, const std::string& colour, const std::string& label,
                       int label_row = 0);
  // Text at data coordinates.
  void text(double x, double y, const std::string& text, const std::string& anchor = "start");
  void legend(std::vector<LegendEntry> entries) { legend_ = std::move(entries); }
  // Y tick labels replaced by names (for a timeline's rows): value -> name.
  void y_category_labels(std::vector<std::pair<double, std::string>> labels) {
    y_categories_ = std::move(labels);
  }

  // The whole <svg> element: frame, grid, ticks with labels, axis labels, elements, legend.
  std::string render() const;

 private:
  Size size_;
  AxisRange x_, y_;
  std::string clip_id_;
  std::string body_;
  std::vector<LegendEntry> legend_;
  std::vector<std::pair<double, std::string>> y_categories_;
};

}  // namespace deckloc::app::report
