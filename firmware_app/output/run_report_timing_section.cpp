// report.html: per-task histograms of run time (timing.csv), wall and CPU, with p50 and p99.
#include <algorithm>
#include <cmath>
#include <map>

#include "firmware_app/output/run_report_sections.hpp"
#include "firmware_app/output/run_report_svg.hpp"

namespace deckloc::app::report {
namespace {

constexpr int kBins = 40;
// The histogram spans 0 .. this times the larger p99, so one outlier cannot squash the shape;
// samples beyond fall in an overflow count stated under the plot.
constexpr double kRangeOverP99 = 1.5;
constexpr double kMinRangeMs = 0.01;
constexpr double kLineWidth = 2.0;
constexpr int kPlotWidth = 540;
constexpr int kPlotHeight = 220;
constexpr double kCountHeadroom = 1.25;  // room above the tallest bin for the marker labels
constexpr int kMaxMsDecimals = 6;
const char* const kWallColour = "#1f77b4";
const char* const kCpuColour = "#ff7f0e";
const char* const kMarkerColour = "#444";

// Three significant digits, so a 2 us task reads 0.00200 and a 300 ms one 300.
std::string ms_text(double ms) {
  const int magnitude = ms > 0.0 ? static_cast<int>(std::floor(std::log10(ms))) : 0;
  return format_number(ms, std::clamp(2 - magnitude, 0, kMaxMsDecimals));
}

// Nearest-rank percentile (p in 0..100) of a non-empty series.
double percentile(std::vector<double> values, double p) {
  const auto rank = static_cast<std::size_t>(
      std::clamp(std::ceil(p / 100.0 * values.size()) - 1.0, 0.0, values.size() - 1.0));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(rank), values.end());
  return values[rank];
}

struct Series {
  std::vector<double> wall, cpu;
  std::size_t slips = 0;
};

// A histogram as a step outline: (bin edge, count) pairs.
std::vector<std::pair<double, double>> outline(const std::vector<double>& values, double range,
                                               std::size_t& overflow, double& max_count) {
  std::vector<double> counts(kBins, 0.0);
  overflow = 0;
  for (const double v : values) {
    if (v > range) {
      ++overflow;
      continue;
    }
    counts[std::min(kBins - 1, static_cast<int>(v / range * kBins))] += 1.0;
  }
  std::vector<std::pair<double, double>> points{{0.0, 0.0}};
  const double width = range / kBins;
  for (int b = 0; b < kBins; ++b) {
    points.emplace_back(b * width, counts[b]);
    points.emplace_back((b + 1) * width, counts[b]);
    max_count = std::max(max_count, counts[b]);
  }
  points.emplace_back(range, 0.0);
  return points;
}

// One panel: the histogram of one metric with its p50 and p99 marked.
std::string metric_panel(const std::string& id, const std::vector<double>& values,
                         const std::string& metric, const std::string& colour) {
  const double p50 = percentile(values, 50), p99 = percentile(values, 99);
  const double range = std::max(kRangeOverP99 * p99, kMinRangeMs);
  std::size_t overflow = 0;
  double max_count = 1.0;
  const auto line = outline(values, range, overflow, max_count);
  SvgPlot::Size size;
  size.width = kPlotWidth;
  size.height = kPlotHeight;
  SvgPlot plot(id, size, {0.0, range, metric + " per activation [ms]"},
               {0.0, max_count * kCountHeadroom, "activations"});
  plot.polyline(line, colour, kLineWidth);
  plot.vertical_marker(p50, kMarkerColour, "p50 " + ms_text(p50) + " ms", 0);
  plot.vertical_marker(p99, kMarkerColour, "p99 " + ms_text(p99) + " ms", 1);
  std::string html = plot.render();
  if (overflow > 0) {
    html += "<br>" + escape_xml(std::to_string(overflow) + " activations above " +
                                ms_text(range) + " ms not drawn");
  }
  return "<div class=\"panel\">" + html + "</div>\n";
}

std::string task_histogram(const std::string& task, const Series& s) {
  std::string html = "<figure class=\"task\"><figcaption><b>" + escape_xml(task) + "</b>: " +
                     std::to_string(s.wall.size()) + " activations, " + std::to_string(s.slips) +
                     " deadline slips, max wall " +
                     ms_text(*std::max_element(s.wall.begin(), s.wall.end())) +
                     " ms, max CPU " +
                     ms_text(*std::max_element(s.cpu.begin(), s.cpu.end())) +
                     " ms</figcaption>\n<div class=\"grid\">\n";
  html += metric_panel("timing-wall-" + task, s.wall, "wall time", kWallColour);
  html += metric_panel("timing-cpu-" + task, s.cpu, "thread CPU time", kCpuColour);
  return html + "</div></figure>\n";
}

}  // namespace

std::string timing_section(const RunReportInputs& inputs) {
  const std::string title = "Task timing";
  std::string body = paragraph(
      "Run time of each task activation from timing.csv: wall-clock ms (left) and thread CPU ms "
      "(right), each with its p50 and p99 marked; each axis spans 1.5 times its p99, so the "
      "rare longer activations are counted under the plot rather than squashing it. On a shared "
      "machine wall time includes waiting for a core; CPU time is the task's own work.");
  if (!inputs.timing.present) {
    body += paragraph("timing.csv is absent: the run wrote no timing record.", "absent");
    return section("timing", title, body);
  }
  std::map<std::string, Series> tasks;
  std::vector<std::string> order;
  for (const TimingRow& r : inputs.timing.rows) {
    if (!tasks.count(r.task)) order.push_back(r.task);
    Series& s = tasks[r.task];
    s.wall.push_back(r.wall_ms);
    s.cpu.push_back(r.cpu_ms);
    s.slips += r.deadline_slip ? 1 : 0;
  }
  if (order.empty()) {
    body += paragraph("timing.csv holds no readable activation.", "absent");
  } else {
    for (const std::string& task : order) body += task_histogram(task, tasks[task]);
  }
  body += problem_list(inputs.timing.problems);
  return section("timing", title, body);
}

}  // namespace deckloc::app::report
