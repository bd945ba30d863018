#include "sim_hal/replay/kitti_imu_io.hpp"

#include <cstdio>
#include <stdexcept>
#include <string_view>

#include "sim_hal/replay/kitti_text.hpp"

namespace deckloc::sim {

namespace {

constexpr std::size_t kColumns = 7;

std::vector<std::string_view> split_commas(std::string_view text) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    fields.push_back(text.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

}  // namespace

std::string imu_csv_line(const hal::ImuSample& sample) {
  char text[256];
  const auto& f = sample.specific_force;
  const auto& w = sample.angular_rate;
  std::snprintf(text, sizeof text, "%.9f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                to_seconds(sample.stamp), f[0], f[1], f[2], w[0], w[1], w[2]);
  return text;
}

std::vector<hal::ImuSample> read_imu_csv(const std::string& path) {
  const std::vector<NumberedLine> lines = read_text_lines(path);
  if (lines.empty() || lines.front().text != kImuCsvHeader) {
    throw std::runtime_error(path + ":1: expected the header '" + std::string(kImuCsvHeader) + "'");
  }
  std::vector<hal::ImuSample> samples;
  samples.reserve(lines.size() - 1);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const NumberedLine& line = lines[i];
    const std::vector<std::string_view> fields = split_commas(line.text);
    double v[kColumns] = {};
    bool ok = fields.size() == kColumns;
    for (std::size_t c = 0; ok && c < kColumns; ++c) ok = parse_finite_double(fields[c], v[c]);
    if (!ok) {
      throw std::runtime_error(line_prefix(path, line) + " expected 7 numbers (" + kImuCsvHeader +
                               "), got '" + line.text + "'");
    }
    hal::ImuSample s;
    s.stamp = from_seconds(v[0]);
    if (!samples.empty() && s.stamp <= samples.back().stamp) {
      throw std::runtime_error(line_prefix(path, line) + " time " + std::string(fields[0]) +
                               " s is not after the previous line's; times must increase");
    }
    s.specific_force = {v[1], v[2], v[3]};
    s.angular_rate = {v[4], v[5], v[6]};
    samples.push_back(s);
  }
  return samples;
}

}  // namespace deckloc::sim
