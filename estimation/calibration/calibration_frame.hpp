#pragma once
// The input of the mutual-information calibration: one 8-bit gray image, the lidar points with
// their intensity expressed in the lidar frame at the image's capture time, and the rectified
// pinhole intrinsics of that image. estimation/ sees no HAL: the caller converts a camera frame
// and a (deskewed, or time-selected) lidar sweep into this; a test builds one directly.
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace deckloc::est::calib {

struct PinholeIntrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // pixels; OpenCV convention (pixel centres)

  bool valid() const { return fx > 0.0 && fy > 0.0; }
};

struct IntensityPoint {
  Eigen::Vector3d p_lidar = Eigen::Vector3d::Zero();  // lidar frame at the image time, metres
  double intensity = 0.0;                             // sensor-reported reflectivity, 0..1
};

struct CalibrationFrame {
  cv::Mat gray;  // CV_8UC1, rectified with `intrinsics`
  std::vector<IntensityPoint> points;
};

}  // namespace deckloc::est::calib
