#include "sim_hal/replay/kitti_text.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace deckloc::sim {

namespace {

bool is_blank(std::string_view text) {
  return text.find_first_not_of(" \t") == std::string_view::npos;
}

void require_not_blank(const std::string& path, const NumberedLine& line) {
  if (is_blank(line.text)) throw std::runtime_error(line_prefix(path, line) + " empty line");
}

}  // namespace

std::string line_prefix(const std::string& path, const NumberedLine& line) {
  return path + ":" + std::to_string(line.number) + ":";
}

std::vector<NumberedLine> read_text_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::vector<NumberedLine> lines;
  std::string text;
  int number = 0;
  while (std::getline(in, text)) {
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    lines.push_back({number, text});
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  while (!lines.empty() && is_blank(lines.back().text)) lines.pop_back();
  return lines;
}

std::vector<std::string_view> split_whitespace(std::string_view text) {
  std::vector<std::string_view> tokens;
  std::size_t pos = 0;
  while (true) {
    const std::size_t begin = text.find_first_not_of(" \t", pos);
    if (begin == std::string_view::npos) break;
    const std::size_t end = text.find_first_of(" \t", begin);
    tokens.push_back(text.substr(begin, end == std::string_view::npos ? end : end - begin));
    if (end == std::string_view::npos) break;
    pos = end;
  }
  return tokens;
}

bool parse_finite_double(std::string_view token, double& value) {
  // from_chars rejects a leading '+', which printf-style writers may emit.
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* first = token.data();
  const char* last = token.data() + token.size();
  const auto result = std::from_chars(first, last, value);
  return result.ec == std::errc() && result.ptr == last && std::isfinite(value);
}

void parse_numbers(const std::vector<std::string_view>& tokens, std::size_t expected,
                   const std::string& where, double* out) {
  if (tokens.size() != expected) {
    throw std::runtime_error(where + ": expected " + std::to_string(expected) + " numbers, found " +
                             std::to_string(tokens.size()));
  }
  for (std::size_t i = 0; i < expected; ++i) {
    if (!parse_finite_double(tokens[i], out[i])) {
      throw std::runtime_error(where + ": '" + std::string(tokens[i]) + "' is not a number");
    }
  }
}

std::vector<TimeNs> read_timestamps_file(const std::string& path) {
  std::vector<TimeNs> times;
  const std::vector<NumberedLine> lines = read_text_lines(path);
  times.reserve(lines.size());
  for (const NumberedLine& line : lines) {
    require_not_blank(path, line);
    const std::vector<std::string_view> tokens = split_whitespace(line.text);
    double seconds = 0.0;
    if (tokens.size() != 1 || !parse_finite_double(tokens[0], seconds)) {
      throw std::runtime_error(line_prefix(path, line) + " cannot read a time in seconds from '" +
                               line.text + "'");
    }
    const TimeNs t = from_seconds(seconds);
    // Strictly increasing: two samples of one sensor at the same instant would make time order
    // ambiguous for the loop.
    if (!times.empty() && t <= times.back()) {
      throw std::runtime_error(line_prefix(path, line) + " time " + std::string(tokens[0]) +
                               " s is not after the previous line's; timestamps must increase");
    }
    times.push_back(t);
  }
  return times;
}

std::vector<KittiMatrix3x4> read_kitti_poses_file(const std::string& path) {
  std::vector<KittiMatrix3x4> poses;
  const std::vector<NumberedLine> lines = read_text_lines(path);
  poses.reserve(lines.size());
  for (const NumberedLine& line : lines) {
    require_not_blank(path, line);
    KittiMatrix3x4 m{};
    parse_numbers(split_whitespace(line.text), m.size(), line_prefix(path, line) + " pose",
                  m.data());
    poses.push_back(m);
  }
  return poses;
}

std::vector<hal::PoseStamped> read_tum_poses_file(const std::string& path) {
  constexpr double kUnitQuaternionTolerance = 1e-6;
  std::vector<hal::PoseStamped> poses;
  const std::vector<NumberedLine> lines = read_text_lines(path);
  poses.reserve(lines.size());
  for (const NumberedLine& line : lines) {
    if (!line.text.empty() && line.text[0] == '#') continue;  // TUM comment
    require_not_blank(path, line);
    double v[8] = {};
    parse_numbers(split_whitespace(line.text), 8, line_prefix(path, line) + " pose (t tx ty tz qx qy qz qw)", v);
    hal::PoseStamped p;
    p.stamp = from_seconds(v[0]);
    if (!poses.empty() && p.stamp <= poses.back().stamp) {
      throw std::runtime_error(line_prefix(path, line) + " time is not after the previous line's");
    }
    const double norm = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
    if (std::abs(norm - 1.0) > kUnitQuaternionTolerance) {
      throw std::runtime_error(line_prefix(path, line) + " quaternion norm " + std::to_string(norm) +
                               " is not 1 (allowed 1 +- 1e-6)");
    }
    p.pose.translation = {v[1], v[2], v[3]};
    p.pose.quaternion_xyzw = {v[4], v[5], v[6], v[7]};
    poses.push_back(p);
  }
  return poses;
}

}  // namespace deckloc::sim
