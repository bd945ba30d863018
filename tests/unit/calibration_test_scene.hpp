#pragma once
// A synthetic image/scan pair for the MI calibration tests: a painted floor and a painted back
// wall (two planes, so the points span depths from ~3 to 12 m and a rotation cannot be traded
// for a translation as it can on a single fronto-parallel plane). The paint is a non-periodic
// pattern of 0.4 m cells, each with its own pseudo-random shade. The camera sees the shade as a
// gray level; the lidar reports a different, non-linear function of it as intensity (MI only
// needs the two to be dependent), plus noise.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "estimation/calibration/calibration_frame.hpp"

namespace deckloc::test {

class PaintedCorner {
 public:
  static constexpr double kFloorBelowCamera_m = 1.5;  // floor plane y = +1.5 (optical: y down)
  static constexpr double kWallDepth_m = 12.0;        // wall plane z = 12
  static constexpr double kCell_m = 0.4;

  // Shade 0..1 of the paint at a point on the floor or the wall (camera frame).
  static double shade(const Eigen::Vector3d& p) {
    const bool on_wall = p.z() >= kWallDepth_m - 1e-9;
    const double a = p.x(), b = on_wall ? p.y() : p.z();
    const auto i = static_cast<std::int64_t>(std::floor(a / kCell_m));
    const auto j = static_cast<std::int64_t>(std::floor(b / kCell_m));
    std::uint64_t h = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^
                      static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^ (on_wall ? 0x1234567ull : 0ull);
    h ^= h >> 29;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 32;
    return static_cast<double>(h % 1000) / 999.0;
  }

  // First hit of the ray origin + s dir (camera frame), s > 0.
  static std::optional<Eigen::Vector3d> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
    double best = INFINITY;
    if (dir.y() > 1e-9) {
      const double s = (kFloorBelowCamera_m - origin.y()) / dir.y();
      if (s > 0.0 && (origin + s * dir).z() < kWallDepth_m) best = s;
    }
    if (dir.z() > 1e-9) {
      const double s = (kWallDepth_m - origin.z()) / dir.z();
      if (s > 0.0 && s < best && (origin + s * dir).y() <= kFloorBelowCamera_m) best = s;
    }
    if (!std::isfinite(best)) return std::nullopt;
    return origin + best * dir;
  }

  static est::calib::PinholeIntrinsics intrinsics() { return {500.0, 500.0, 319.5, 239.5}; }

  // Gray = 30 + 200 shade.
  static cv::Mat image() {
    const est::calib::PinholeIntrinsics K = intrinsics();
    cv::Mat gray(480, 640, CV_8UC1);
    for (int v = 0; v < gray.rows; ++v) {
      for (int u = 0; u < gray.cols; ++u) {
        const Eigen::Vector3d dir((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
        const std::optional<Eigen::Vector3d> hit = cast(Eigen::Vector3d::Zero(), dir);
        gray.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(hit ? std::lround(30.0 + 200.0 * shade(*hit)) : 0);
      }
    }
    return gray;
  }

  // The lidar 0.3 m above, 0.1 m left of and 0.2 m behind the camera, axes x forward, y left,
  // z up, tilted a little.
  static Eigen::Isometry3d true_T_camera_lidar() {
    Eigen::Matrix3d optical_from_lidar;
    optical_from_lidar << 0, -1, 0, 0, 0, -1, 1, 0, 0;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                 Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitY()).toRotationMatrix() * optical_from_lidar;
    T.translation() = Eigen::Vector3d(-0.1, -0.3, -0.2);
    return T;
  }

  // A scan on a grid of lidar directions (azimuth +-25 deg, elevation -25..+10 deg, 0.5 deg);
  // intensity = 0.9 - 0.7 shade^2 + N(0, 0.02), clamped to 0..1.
  static std::vector<est::calib::IntensityPoint> scan() {
    const Eigen::Isometry3d T = true_T_camera_lidar();
    std::mt19937 rng(42);
    std::normal_distribution<double> noise(0.0, 0.02);
    std::vector<est::calib::IntensityPoint> points;
    constexpr double kDeg = M_PI / 180.0;
    for (double el = -25.0; el <= 10.0; el += 0.5) {
      for (double az = -25.0; az <= 25.0; az += 0.5) {
        const Eigen::Vector3d dir_lidar(std::cos(el * kDeg) * std::cos(az * kDeg),
                                        std::cos(el * kDeg) * std::sin(az * kDeg), std::sin(el * kDeg));
        const std::optional<Eigen::Vector3d> hit = cast(T.translation(), T.linear() * dir_lidar);
        if (!hit) continue;
        const double s = shade(*hit);
        const double intensity = std::clamp(0.9 - 0.7 * s * s + noise(rng), 0.0, 1.0);
        points.push_back({T.inverse() * *hit, intensity});
      }
    }
    return points;
  }
};

}  // namespace deckloc::test
