#include "estimation/calibration/extrinsic_estimate.hpp"

namespace deckloc::est::calib {

Vector6 extrinsic_difference(const Isometry3& T, const Isometry3& T_ref) {
  Vector6 x;
  x.head<3>() = T.translation() - T_ref.translation();
  const Eigen::AngleAxisd aa(T.linear() * T_ref.linear().transpose());
  x.tail<3>() = aa.angle() * aa.axis();
  return x;
}

}  // namespace deckloc::est::calib
