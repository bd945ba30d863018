#include "sim_hal/sensors/stereo_camera_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace deckloc::sim {

Eigen::Isometry3d StereoCameraModel::T_left_right() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(baseline_m, 0.0, 0.0);
  return T;
}

Eigen::Vector2d StereoCameraModel::project_left(const Eigen::Vector3d& p_left) const {
  return {fx() * p_left.x() / p_left.z() + cx_px, fy() * p_left.y() / p_left.z() + cy_px};
}

Eigen::Vector2d StereoCameraModel::project_right(const Eigen::Vector3d& p_left) const {
  return {fx() * (p_left.x() - baseline_m) / p_left.z() + cx_px,
          fy() * p_left.y() / p_left.z() + cy_px};
}

void StereoCameraModel::validate() const {
  auto require = [](bool ok, const char* field) {
    if (!ok) throw std::invalid_argument(std::string("StereoCameraModel: bad ") + field);
  };
  require(width_px > 0, "width_px");
  require(height_px > 0, "height_px");
  require(rate_hz > 0.0, "rate_hz");
  require(baseline_m > 0.0, "baseline_m");
  require(focal_length_mm > 0.0, "focal_length_mm");
  require(pixel_pitch_um > 0.0, "pixel_pitch_um");
}

StereoCameraModel StereoCameraModel::scaled(double k) const {
  StereoCameraModel c = *this;
  c.width_px = static_cast<int>(std::lround(width_px * k));
  c.height_px = static_cast<int>(std::lround(height_px * k));
  c.cx_px = cx_px * k;
  c.cy_px = cy_px * k;
  c.pixel_pitch_um = pixel_pitch_um / k;  // fewer, larger pixels behind the same lens
  return c;
}

}  // namespace deckloc::sim
