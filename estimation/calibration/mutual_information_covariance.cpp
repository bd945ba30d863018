#include "estimation/calibration/mutual_information_covariance.hpp"

#include "estimation/calibration/mutual_information_calibration.hpp"
#include "estimation/calibration/mutual_information_objective.hpp"

namespace deckloc::est::calib {

Matrix6 mutual_information_covariance(const std::vector<CalibrationFrame>& frames, const PinholeIntrinsics& intrinsics,
                                      const Isometry3& T_camera_lidar, const MutualInformationConfig& mi_config,
                                      const MutualInformationCovarianceConfig& config) {
  Matrix6 cov = Matrix6::Zero();
  for (int i = 0; i < 6; ++i) {
    cov(i, i) = i < 3 ? config.unobserved_translation_variance_m2 : config.unobserved_rotation_variance_rad2;
  }
  if (frames.empty() || mi_config.levels.empty() || !intrinsics.valid()) return cov;
  const SearchLevel& finest = mi_config.levels.back();
  MutualInformationObjective objective(frames, intrinsics, finest.histogram, finest.image_blur_sigma_px,
                                       mi_config.min_depth_m, mi_config.max_range_m);
  const MutualInformationValue at = objective.evaluate(T_camera_lidar);
  if (at.projected_points < mi_config.min_projected_points) return cov;
  for (int i = 0; i < 6; ++i) {
    const double h = i < 3 ? config.translation_step_m : config.rotation_step_rad;
    Vector6 dx = Vector6::Zero();
    dx[i] = h;
    const double plus = objective.evaluate(perturbed_extrinsic(T_camera_lidar, dx)).mutual_information;
    const double minus = objective.evaluate(perturbed_extrinsic(T_camera_lidar, -dx)).mutual_information;
    const double curvature = (2.0 * at.mutual_information - plus - minus) / (h * h);  // -d^2 MI / dx^2
    const double information = static_cast<double>(at.projected_points) * curvature;
    if (information > 1.0 / cov(i, i)) cov(i, i) = 1.0 / information;
  }
  return cov;
}

}  // namespace deckloc::est::calib
