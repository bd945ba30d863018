#pragma once
// The simulated stereo rig of the paper (§5): a rectified pinhole pair, 8-bit gray.
//
// Defaults: 1920 x 1080 at 30 Hz, baseline 0.07 m, principal point (960, 540), 16 mm lens. The
// paper gives no pixel pitch; we take 5.86 um (Sony IMX174-class global-shutter sensor), so
// fx = fy = 16 mm / 5.86 um = 2730.4 px (horizontal field of view 38.8 degrees).
//
// Frames: each camera is an OpenCV optical frame (z forward, x right, y down). The pair is
// rectified, so the right camera sits at +baseline along the left camera's x axis with the same
// orientation: T_left_right = translation (baseline, 0, 0), and a point (X, Y, Z) in the left
// frame projects to u_l = fx X / Z + cx, u_r = fx (X - b) / Z + cx (paper eq. 11).
// Pixel convention: OpenCV, integer coordinates at pixel centres.
#include <Eigen/Geometry>

namespace deckloc::sim {

struct StereoCameraModel {
  int width_px = 1920;
  int height_px = 1080;
  double rate_hz = 30.0;
  double baseline_m = 0.07;
  double cx_px = 960.0;
  double cy_px = 540.0;
  double focal_length_mm = 16.0;
  double pixel_pitch_um = 5.86;  // square pixels: fx == fy

  double fx() const { return focal_length_mm * 1e3 / pixel_pitch_um; }
  double fy() const { return fx(); }
  Eigen::Isometry3d T_left_right() const;
  // Pixel of a point in the left camera frame (Z > 0), in the left or the right image.
  Eigen::Vector2d project_left(const Eigen::Vector3d& p_left) const;
  Eigen::Vector2d project_right(const Eigen::Vector3d& p_left) const;
  // Disparity u_l - u_r of a point at depth Z: fx b / Z.
  double disparity_px(double depth_m) const { return fx() * baseline_m / depth_m; }
  // The same camera with `k` times the pixels per side and the same field of view (the focal
  // length in pixels and the principal point scale with it): for quick runs and tests.
  StereoCameraModel scaled(double k) const;
  // Validates the fields; throws std::invalid_argument naming the bad one.
  void validate() const;
};

}  // namespace deckloc::sim
