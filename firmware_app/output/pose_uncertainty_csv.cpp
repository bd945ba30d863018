#include "firmware_app/output/pose_uncertainty_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <stdexcept>
#include <string_view>

namespace deckloc::app {
namespace {

constexpr const char* kHeader =
    "stamp_s,std_x_m,std_y_m,std_z_m,corr_xy,std_yaw_rad,camera_used,lidar_used,coasted";
constexpr std::size_t kFields = 9;
constexpr int kTimeDecimals = 9;  // the TUM files' (tum_trajectory_io.hpp)
constexpr int kValueDigits = 6;   // significant digits of a standard deviation or correlation
constexpr std::size_t kQuotedLineMax = 120;

[[noreturn]] void throw_line_error(const std::string& path, std::size_t line_number,
                                   const std::string& what, std::string_view line) {
  const std::string_view shown = line.substr(0, kQuotedLineMax);
  throw std::runtime_error(path + ":" + std::to_string(line_number) + ": " + what + ": '" +
                           std::string(shown) + (line.size() > kQuotedLineMax ? "...'" : "'"));
}

}  // namespace

PoseUncertaintyCsvWriter::PoseUncertaintyCsvWriter(const std::string& path)
    : path_(path), file_(path) {
  if (!file_) throw std::runtime_error(path + ": cannot open for writing");
  file_ << kHeader << '\n';
}

void PoseUncertaintyCsvWriter::append(TimeNs stamp, const PoseQuality& q) {
  if (!q.known) return;
  const auto& P = q.position_covariance;  // xx, xy, xz, yy, yz, zz
  const double sx = std::sqrt(std::max(0.0, P[0])), sy = std::sqrt(std::max(0.0, P[3]));
  const double sz = std::sqrt(std::max(0.0, P[5]));
  const double corr = sx > 0 && sy > 0 ? std::clamp(P[1] / (sx * sy), -1.0, 1.0) : 0.0;
  file_ << std::fixed << std::setprecision(kTimeDecimals) << to_seconds(stamp) << std::defaultfloat
        << std::setprecision(kValueDigits) << ',' << sx << ',' << sy << ',' << sz << ',' << corr
        << ',' << std::sqrt(std::max(0.0, q.yaw_variance)) << ',' << (q.camera_used ? 1 : 0) << ','
        << (q.lidar_used ? 1 : 0) << ',' << (q.coasted ? 1 : 0) << '\n';
}

void PoseUncertaintyCsvWriter::close() {
  if (!file_.is_open()) return;
  file_.close();
  if (!file_) throw std::runtime_error(path_ + ": write failed");
}

std::vector<est::ReportedPoseUncertainty> read_pose_uncertainty_csv(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot open");
  std::string line;
  std::size_t line_number = 1;
  if (!std::getline(file, line) || line != kHeader) {
    throw_line_error(path, 1, std::string("expected the header ") + kHeader, line);
  }
  std::vector<est::ReportedPoseUncertainty> rows;
  while (std::getline(file, line)) {
    ++line_number;
    if (line.empty()) continue;
    double v[kFields];
    std::size_t n = 0;
    const char* p = line.data();
    const char* const end = line.data() + line.size();
    for (; n < kFields; ++n) {
      const auto [stop, error] = std::from_chars(p, end, v[n]);
      if (error != std::errc() || !std::isfinite(v[n])) {
        throw_line_error(path, line_number,
                         "field " + std::to_string(n + 1) + " is not a finite number", line);
      }
      p = stop;
      if (n + 1 < kFields) {
        if (p == end || *p != ',')
          throw_line_error(path, line_number, "expected 9 comma-separated fields", line);
        ++p;
      }
    }
    if (p != end) throw_line_error(path, line_number, "expected 9 comma-separated fields", line);
    for (std::size_t i : {1, 2, 3, 5}) {
      if (v[i] < 0) throw_line_error(path, line_number, "a standard deviation is negative", line);
    }
    if (v[4] < -1.0 || v[4] > 1.0)
      throw_line_error(path, line_number, "corr_xy outside [-1, 1]", line);
    for (std::size_t i : {6, 7, 8}) {
      if (v[i] != 0.0 && v[i] != 1.0)
        throw_line_error(path, line_number, "camera_used, lidar_used and coasted are 0 or 1", line);
    }
    if (!rows.empty() && v[0] < rows.back().t)
      throw_line_error(path, line_number, "time goes backwards", line);
    est::ReportedPoseUncertainty r;
    r.t = v[0];
    r.horizontal_covariance << v[1] * v[1], v[4] * v[1] * v[2], v[4] * v[1] * v[2], v[2] * v[2];
    r.yaw_variance = v[5] * v[5];
    rows.push_back(r);
  }
  return rows;
}

std::string uncertainty_file_for(const std::string& estimate_file) {
  if (estimate_file == "fused.tum") return "fused_uncertainty.csv";
  if (estimate_file == "predicted.tum") return "predicted_uncertainty.csv";
  return {};
}

}  // namespace deckloc::app
