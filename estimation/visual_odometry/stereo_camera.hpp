#pragma once
// The inputs of the visual odometry: a rectified stereo pair of 8-bit gray images and the
// pinhole intrinsics shared by both cameras (KITTI calib.txt P0/P1 give fx, fy, cx, cy and the
// baseline b = -P1[0][3] / fx). Any size works (KITTI 1241x376, the deck camera 1920x1080).
#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace deckloc::est::vo {

struct StereoIntrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double baseline_m = 0.0;  // right camera centre at +b along the left camera's x axis

  // The stereo projection pi of eq. 11: [fx X/Z + cx, fy Y/Z + cy, fx (X - b)/Z + cx].
  Eigen::Vector3d project(const Eigen::Vector3d& p_c) const {
    const double iz = 1.0 / p_c.z();
    return {fx * p_c.x() * iz + cx, fy * p_c.y() * iz + cy, fx * (p_c.x() - baseline_m) * iz + cx};
  }
  // Inverse of the left projection at depth z.
  Eigen::Vector3d back_project(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
  double depth_from_disparity(double d_px) const { return fx * baseline_m / d_px; }
  bool valid() const { return fx > 0.0 && fy > 0.0 && baseline_m > 0.0; }
};

// A non-owning view of one rectified pair. `stamp_s` is the capture time (seconds, any epoch);
// the odometry uses differences only, for the constant-velocity prediction.
struct StereoFrameView {
  cv::Mat left;   // CV_8UC1, rectified
  cv::Mat right;  // CV_8UC1, same size
  double stamp_s = 0.0;

  // Wraps caller-owned buffers without copying.
  static StereoFrameView wrap(const std::uint8_t* left, const std::uint8_t* right, int width,
                              int height, int stride_bytes, double stamp_s) {
    StereoFrameView v;
    v.left = cv::Mat(height, width, CV_8UC1, const_cast<std::uint8_t*>(left),
                     static_cast<std::size_t>(stride_bytes));
    v.right = cv::Mat(height, width, CV_8UC1, const_cast<std::uint8_t*>(right),
                      static_cast<std::size_t>(stride_bytes));
    v.stamp_s = stamp_s;
    return v;
  }
};

}  // namespace deckloc::est::vo
