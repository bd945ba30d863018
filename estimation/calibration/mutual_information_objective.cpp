#include "estimation/calibration/mutual_information_objective.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace deckloc::est::calib {
namespace {

constexpr double kGrayLevels = 255.0;  // 8-bit image: gray / 255 is in [0, 1]

// Bilinear interpolation: the gray level, and so MI, moves continuously with the projection.
double bilinear(const cv::Mat& image, double u, double v) {
  const int u0 = std::min(static_cast<int>(u), image.cols - 2);
  const int v0 = std::min(static_cast<int>(v), image.rows - 2);
  const double a = u - u0, b = v - v0;
  const float* r0 = image.ptr<float>(v0);
  const float* r1 = image.ptr<float>(v0 + 1);
  return (1.0 - b) * ((1.0 - a) * r0[u0] + a * r0[u0 + 1]) + b * ((1.0 - a) * r1[u0] + a * r1[u0 + 1]);
}

}  // namespace

MutualInformationObjective::MutualInformationObjective(const std::vector<CalibrationFrame>& frames,
                                                       const PinholeIntrinsics& intrinsics,
                                                       const HistogramConfig& histogram,
                                                       double image_blur_sigma_px, double min_depth_m,
                                                       double max_range_m)
    : frames_(frames),
      intrinsics_(intrinsics),
      histogram_config_(histogram),
      min_depth_m_(min_depth_m),
      max_range2_m2_(max_range_m * max_range_m),
      histogram_(histogram.intensity_bins, histogram.gray_bins) {
  for (const CalibrationFrame& f : frames_) {
    if (f.gray.type() != CV_8UC1 || f.gray.cols < 2 || f.gray.rows < 2) {
      throw std::invalid_argument("MutualInformationObjective: images must be 8-bit gray, 2x2 or more");
    }
    cv::Mat image;
    f.gray.convertTo(image, CV_32F);
    if (image_blur_sigma_px > 0.0) {
      cv::GaussianBlur(image, image, cv::Size(0, 0), image_blur_sigma_px, image_blur_sigma_px,
                       cv::BORDER_REPLICATE);
    }
    images_.push_back(image);
  }
  if (histogram_config_.stretch_intensity_range) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const CalibrationFrame& f : frames_) {
      for (const IntensityPoint& p : f.points) {
        lo = std::min(lo, p.intensity);
        hi = std::max(hi, p.intensity);
      }
    }
    if (hi > lo) {
      intensity_min_ = lo;
      intensity_scale_ = 1.0 / (hi - lo);
    }
  }
}

MutualInformationValue MutualInformationObjective::evaluate(const Isometry3& T_camera_lidar) {
  histogram_.clear();
  const Eigen::Matrix3d R = T_camera_lidar.linear();
  const Eigen::Vector3d t = T_camera_lidar.translation();
  const PinholeIntrinsics& K = intrinsics_;
  int projected = 0;
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const cv::Mat& image = images_[i];
    const double u_max = image.cols - 1, v_max = image.rows - 1;
    for (const IntensityPoint& p : frames_[i].points) {
      if (p.p_lidar.squaredNorm() > max_range2_m2_) continue;  // fixed per point: no extrinsic dependence
      const Eigen::Vector3d pc = R * p.p_lidar + t;  // T I of eq. 2
      if (pc.z() < min_depth_m_) continue;           // behind the camera, or too near
      const double u = K.fx * pc.x() / pc.z() + K.cx;  // K of eq. 2
      const double v = K.fy * pc.y() / pc.z() + K.cy;
      if (!(u >= 0.0 && v >= 0.0 && u <= u_max && v <= v_max)) continue;
      histogram_.add((p.intensity - intensity_min_) * intensity_scale_,
                     bilinear(image, u, v) / kGrayLevels);
      ++projected;
    }
  }
  histogram_.smooth(histogram_config_.smoothing_sigma_bins);
  return {histogram_.mutual_information(), projected};
}

}  // namespace deckloc::est::calib
