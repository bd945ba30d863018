#pragma once
// MI(X, Y; T) of eq. 7 for a candidate extrinsic T_camera_lidar: every lidar point of every frame
// is projected into its image by C = K T I (eq. 2), points behind the camera or outside the image
// are dropped, and the (intensity, gray) pairs of the others go into one joint histogram, so
// several frames aggregate into one estimate. The images are prepared once (blurred, as floats)
// for one search level; each evaluation then only projects and bins.
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

#include "estimation/calibration/calibration_frame.hpp"
#include "estimation/calibration/joint_histogram.hpp"
#include "estimation/calibration/mutual_information_config.hpp"
#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::est::calib {

struct MutualInformationValue {
  double mutual_information = 0.0;  // nats
  int projected_points = 0;         // points that landed in an image, over all frames
};

class MutualInformationObjective {
 public:
  // `frames` must outlive the objective (their points are read on every evaluation). Points
  // farther than `max_range_m` from the lidar are not used (MutualInformationConfig::max_range_m).
  MutualInformationObjective(const std::vector<CalibrationFrame>& frames,
                             const PinholeIntrinsics& intrinsics, const HistogramConfig& histogram,
                             double image_blur_sigma_px, double min_depth_m,
                             double max_range_m = std::numeric_limits<double>::infinity());

  // Not const: fills the objective's own histogram (no allocation per evaluation).
  MutualInformationValue evaluate(const Isometry3& T_camera_lidar);

 private:
  const std::vector<CalibrationFrame>& frames_;
  PinholeIntrinsics intrinsics_;
  HistogramConfig histogram_config_;
  double min_depth_m_;
  double max_range2_m2_;  // max_range_m squared
  std::vector<cv::Mat> images_;  // CV_32FC1 gray 0..255, blurred
  double intensity_min_ = 0.0, intensity_scale_ = 1.0;
  JointHistogram histogram_;
};

}  // namespace deckloc::est::calib
