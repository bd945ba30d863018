#include "estimation/fusion/deck_pose_uncertainty.hpp"

#include <cmath>
#include <limits>

namespace deckloc::est::fusion {

DeckPoseUncertainty deck_pose_uncertainty(const Eigen::Isometry3d& T_deck_body,
                                          const Matrix6d& covariance) {
  const Eigen::Matrix3d R = T_deck_body.linear();
  DeckPoseUncertainty u;
  u.position_covariance = R * covariance.topLeftCorner<3, 3>() * R.transpose();
  const Eigen::Matrix3d rotation_deck = R * covariance.bottomRightCorner<3, 3>() * R.transpose();
  // ψ and θ of R = Rz(ψ)·Ry(θ)·Rx(φ): R(1,0) = sinψ·cosθ, R(0,0) = cosψ·cosθ, R(2,0) = -sinθ.
  const double psi = std::atan2(R(1, 0), R(0, 0));
  const double cos_theta = std::hypot(R(0, 0), R(1, 0));
  // At θ = ±90° the heading is not defined (gimbal lock); a taxiing aircraft never gets there.
  constexpr double kMinCosPitch = 1e-9;
  if (cos_theta < kMinCosPitch) {
    u.yaw_variance = std::numeric_limits<double>::infinity();
    return u;
  }
  const double tan_theta = -R(2, 0) / cos_theta;
  const Eigen::RowVector3d dpsi_domega(tan_theta * std::cos(psi), tan_theta * std::sin(psi), 1.0);
  u.yaw_variance = dpsi_domega * rotation_deck * dpsi_domega.transpose();
  return u;
}

}  // namespace deckloc::est::fusion
