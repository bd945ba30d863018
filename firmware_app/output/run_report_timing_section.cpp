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
constexpr int kPlotWidth = 560;
constexpr int kPlotHeight = 240;
constexpr int kMsDecimals = 3;
const char* const kWallColour = "#1f77b4";
const char* const kCpuColour = "#ff7f0e";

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

std::string task_histogram(const std::string& task, const Series& s) {
  const double wall50 = percentile(s.wall, 50), wall99 = percentile(s.wall, 99);
  const double cpu50 = percentile(s.cpu, 50), cpu99 = percentile(s.cpu, 99);
  const double range = std::max(kRangeOverP99 * std::max(wall99, cpu99), kMinRangeMs);
  std::size_t wall_over = 0, cpu_over = 0;
  double max_count = 1.0;
  const auto wall_line = outline(s.wall, range, wall_over, max_count);
  const auto cpu_line = outline(s.cpu, range, cpu_over, max_count);
  SvgPlot::Size size;
  size.width = kPlotWidth;
  size.height = kPlotHeight;
  SvgPlot plot("timing-" + task, size, {0.0, range, "run time per activation [ms]"},
               {0.0, max_count * 1.1, "activations"});
  plot.polyline(wall_line, kWallColour, kLineWidth);
  plot.polyline(cpu_line, kCpuColour, kLineWidth, true);
  plot.vertical_marker(wall50, kWallColour, "p50");
  plot.vertical_marker(wall99, kWallColour, "p99");
  plot.vertical_marker(cpu50, kCpuColour, "p50");
  plot.vertical_marker(cpu99, kCpuColour, "p99");
  plot.legend({{"wall p50 " + format_number(wall50, kMsDecimals) + " / p99 " +
                    format_number(wall99, kMsDecimals) + " ms", kWallColour, false, false},
               {"CPU p50 " + format_number(cpu50, kMsDecimals) + " / p99 " +
                    format_number(cpu99, kMsDecimals) + " ms", kCpuColour, true, false}});
  std::string html = "<figure class=\"task\"><figcaption>" + escape_xml(task) + ": " +
                     std::to_string(s.wall.size()) + " activations, " + std::to_string(s.slips) +
                     " deadline slips, max wall " +
                     format_number(*std::max_element(s.wall.begin(), s.wall.end()), kMsDecimals) +
                     " ms, max CPU " +
                     format_number(*std::max_element(s.cpu.begin(), s.cpu.end()), kMsDecimals) +
                     " ms</figcaption>\n" + plot.render();
  if (wall_over + cpu_over > 0) {
    html += paragraph(std::to_string(wall_over) + " wall and " + std::to_string(cpu_over) +
                      " CPU samples above " + format_number(range, kMsDecimals) +
                      " ms are not drawn (see the max above).");
  }
  return html + "</figure>\n";
}

}  // namespace

std::string timing_section(const RunReportInputs& inputs) {
  const std::string title = "Task timing";
  std::string body = paragraph(
      "Run time of each task activation from timing.csv: wall-clock ms (solid) and thread CPU ms "
      "(dashed), with p50 and p99 marked. On a shared machine wall time includes waiting for a "
      "core; CPU time is the task's own work.");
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
    body += "<div class=\"grid\">\n";
    for (const std::string& task : order) body += task_histogram(task, tasks[task]);
    body += "</div>\n";
  }
  body += problem_list(inputs.timing.problems);
  return section("timing", title, body);
}

}  // namespace deckloc::app::report
