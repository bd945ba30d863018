#include "estimation/fusion/odometry_error_model.hpp"

#include <cmath>

namespace deckloc::est::fusion {
Matrix6d diagonal_covariance(double sigma_translation, double sigma_rotation) {
  Matrix6d c = Matrix6d::Zero();
  c.diagonal() << Eigen::Vector3d::Constant(sigma_translation * sigma_translation),
      Eigen::Vector3d::Constant(sigma_rotation * sigma_rotation);
  return c;
}

Matrix6d white_pose_covariance(const OdometryErrorConfig& e) {
  return diagonal_covariance(e.pose_sigma_translation_m, e.pose_sigma_rotation_rad);
}

Matrix6d drift_covariance(const OdometryErrorConfig& e, double span_s) {
  const double root = std::sqrt(span_s);
  return diagonal_covariance(e.drift_translation_m_per_sqrt_s * root, e.drift_rotation_rad_per_sqrt_s * root);
}

Matrix6d walk_covariance(const OdometryErrorConfig& e, const Matrix6d& reported, double span_s) {
  return e.reported_walk_scale * reported + drift_covariance(e, span_s);
}

}  // namespace deckloc::est::fusion
