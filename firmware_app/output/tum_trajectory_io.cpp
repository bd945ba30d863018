#include "firmware_app/output/tum_trajectory_io.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::app {
namespace {

constexpr std::size_t kNumbersPerLine = 8;  // t tx ty tz qx qy qz qw
constexpr char kCommentMarker = '#';
constexpr std::string_view kWhitespace = " \t\r\n\v\f";
// A quaternion this short has a direction (the rotation) set by the 1e-9 print rounding of its
// components rather than by any intended rotation: it is a zeroed or corrupt line.
constexpr double kMinQuaternionNorm = 1e-6;
// Long enough to show any sane line whole, short enough that a binary file gives a readable error.
constexpr std::size_t kMaxQuotedChars = 160;

std::string quoted(std::string_view text) {
  if (text.size() <= kMaxQuotedChars) return "'" + std::string(text) + "'";
  return "'" + std::string(text.substr(0, kMaxQuotedChars)) + "...'";
}

[[noreturn]] void throw_line_error(const std::string& path, std::size_t line_number,
                                   const std::string& what, std::string_view line) {
  throw std::runtime_error(path + ":" + std::to_string(line_number) + ": " + what + ": " +
                           quoted(line));
}

std::vector<std::string_view> split_on_whitespace(std::string_view text) {
  std::vector<std::string_view> tokens;
  std::size_t begin = text.find_first_not_of(kWhitespace);
  while (begin != std::string_view::npos) {
    const std::size_t end = std::min(text.find_first_of(kWhitespace, begin), text.size());
    tokens.push_back(text.substr(begin, end - begin));
    begin = text.find_first_not_of(kWhitespace, end);
  }
  return tokens;
}

// Locale-independent (a German locale must not turn "1.5" into an error) and strict: the whole
// token must be one finite number.
bool parse_finite_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);  // from_chars rejects '+'
  const char* const end = token.data() + token.size();
  const auto [stop, error] = std::from_chars(token.data(), end, value);
  return error == std::errc() && stop == end && std::isfinite(value);
}

// Appends `value` in fixed notation with `decimals` digits after the point. std::to_chars, unlike
// printf and streams, ignores the locale: the file always has a decimal point.
void append_fixed(std::string& line, double value, int decimals) {
  // Widest fixed-notation double: sign, 309 integer digits, point, decimals.
  constexpr std::size_t kMaxIntegerDigits = std::numeric_limits<double>::max_exponent10 + 1;
  constexpr std::size_t kMaxDecimals =
      std::max({TumTrajectoryWriter::kTimeDecimals, TumTrajectoryWriter::kPositionDecimals,
                TumTrajectoryWriter::kQuaternionDecimals});
  std::array<char, kMaxIntegerDigits + kMaxDecimals + 2> buffer{};
  char* begin = buffer.data();
  const auto [end, error] =
      std::to_chars(begin, begin + buffer.size(), value, std::chars_format::fixed, decimals);
  if (error != std::errc()) throw std::logic_error("TUM number does not fit its print buffer");
  // A value that rounds to zero prints as "0.000", never "-0.000": -0 and +0 are the same pose,
  // and one spelling keeps files diffable.
  const auto is_zero_text = [](char c) { return c == '0' || c == '.'; };
  if (*begin == '-' && std::all_of(begin + 1, end, is_zero_text)) ++begin;
  line.append(begin, end);
}

std::string format_time(double t) {
  std::string text;
  append_fixed(text, t, TumTrajectoryWriter::kTimeDecimals);
  return text;
}

}  // namespace

est::Trajectory read_tum_trajectory(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    throw std::runtime_error("cannot open trajectory file '" + path + "': " + std::strerror(errno));
  }
  est::Trajectory trajectory;
  std::string line;
  std::size_t line_number = 0;
  std::size_t previous_pose_line = 0;
  while (std::getline(file, line)) {
    ++line_number;
    const std::size_t first = line.find_first_not_of(kWhitespace);
    if (first == std::string::npos || line[first] == kCommentMarker) continue;

    const std::vector<std::string_view> tokens = split_on_whitespace(line);
    if (tokens.size() != kNumbersPerLine) {
      throw_line_error(path, line_number,
                       "expected " + std::to_string(kNumbersPerLine) +
                           " numbers 't tx ty tz qx qy qz qw', found " +
                           std::to_string(tokens.size()) + " fields",
                       line);
    }
    std::array<double, kNumbersPerLine> v{};
    for (std::size_t i = 0; i < kNumbersPerLine; ++i) {
      if (!parse_finite_double(tokens[i], v[i])) {
        throw_line_error(
            path, line_number,
            "field " + std::to_string(i + 1) + " " + quoted(tokens[i]) + " is not a finite number",
            line);
      }
    }
    const double t = v[0];
    const Eigen::Vector3d position(v[1], v[2], v[3]);
    const Eigen::Quaterniond rotation(v[7], v[4], v[5], v[6]);  // Eigen order: w, x, y, z
    if (rotation.norm() < kMinQuaternionNorm) {
      throw_line_error(path, line_number, "quaternion qx qy qz qw has near-zero norm", line);
    }
    if (!trajectory.empty() && t < trajectory.back().t) {
      throw_line_error(path, line_number,
                       "timestamp " + format_time(t) + " is earlier than " +
                           format_time(trajectory.back().t) + " on line " +
                           std::to_string(previous_pose_line),
                       line);
    }
    trajectory.push_back({t, est::make_isometry(position, rotation)});  // normalises rotation
    previous_pose_line = line_number;
  }
  if (file.bad()) {
    throw std::runtime_error("error reading trajectory file '" + path + "' after line " +
                             std::to_string(line_number));
  }
  return trajectory;
}

TumTrajectoryWriter::TumTrajectoryWriter(const std::string& path, const std::string& description)
    : path_(path), file_(path, std::ios::out | std::ios::trunc) {
  if (!file_) {
    throw std::runtime_error("cannot open trajectory file '" + path_ +
                             "' for writing: " + std::strerror(errno));
  }
  file_ << "# deckloc trajectory, TUM format: t[s] tx ty tz[m] qx qy qz qw (T_world_body)\n";
  std::istringstream description_lines(description);
  for (std::string comment; std::getline(description_lines, comment);) {
    file_ << kCommentMarker << ' ' << comment << '\n';
  }
  if (!file_) throw std::runtime_error("cannot write to trajectory file '" + path_ + "'");
}

TumTrajectoryWriter::~TumTrajectoryWriter() {
  try {
    if (file_.is_open()) close();
  } catch (const std::exception&) {
    // A destructor must not throw; callers who need to know call close() themselves.
  }
}

void TumTrajectoryWriter::append(const est::TimedPose& pose) {
  if (!file_.is_open()) {
    throw std::logic_error("append to closed trajectory file '" + path_ + "'");
  }
  const Eigen::Vector3d position = pose.T.translation();
  Eigen::Quaterniond rotation(pose.T.rotation());
  if (rotation.w() < 0.0) rotation.coeffs() = -rotation.coeffs();
  if (!std::isfinite(pose.t) || !position.allFinite() || !rotation.coeffs().allFinite()) {
    throw std::invalid_argument("non-finite pose at t = " + format_time(pose.t) +
                                " for trajectory file '" + path_ + "'");
  }
  if (poses_written_ > 0 && pose.t < last_time_s_) {
    throw std::invalid_argument("pose time " + format_time(pose.t) + " is earlier than " +
                                format_time(last_time_s_) + " in trajectory file '" + path_ + "'");
  }

  std::string line;
  append_fixed(line, pose.t, kTimeDecimals);
  for (const double p : {position.x(), position.y(), position.z()}) {
    line += ' ';
    append_fixed(line, p, kPositionDecimals);
  }
  for (const double q : {rotation.x(), rotation.y(), rotation.z(), rotation.w()}) {
    line += ' ';
    append_fixed(line, q, kQuaternionDecimals);
  }
  line += '\n';
  file_ << line;
  if (!file_) throw std::runtime_error("cannot write to trajectory file '" + path_ + "'");
  ++poses_written_;
  last_time_s_ = pose.t;
}

void TumTrajectoryWriter::close() {
  if (!file_.is_open()) return;
  file_.flush();
  const bool written = static_cast<bool>(file_);
  file_.close();
  if (!written || file_.fail()) {
    throw std::runtime_error("cannot write to trajectory file '" + path_ + "'");
  }
}

void write_tum_trajectory(const std::string& path, const est::Trajectory& trajectory,
                          const std::string& description) {
  TumTrajectoryWriter writer(path, description);
  for (const est::TimedPose& pose : trajectory) writer.append(pose);
  writer.close();
}

}  // namespace deckloc::app
