#include "firmware_app/config/transform_config.hpp"

#include <cmath>

#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::app {

hal::Pose3 to_pose(const TransformConfig& t) {
  constexpr double kRadPerDeg = M_PI / 180.0;
  const Eigen::Quaterniond q(est::rotation_from_rpy(
      t.rpy_deg[0] * kRadPerDeg, t.rpy_deg[1] * kRadPerDeg, t.rpy_deg[2] * kRadPerDeg));
  hal::Pose3 p;
  p.translation = t.xyz_m;
  p.quaternion_xyzw = {q.x(), q.y(), q.z(), q.w()};
  return p;
}

}  // namespace deckloc::app
