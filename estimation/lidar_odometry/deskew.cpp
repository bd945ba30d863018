#include "estimation/lidar_odometry/deskew.hpp"

namespace deckloc::est::lo {

Eigen::Isometry3d interpolate_motion(const Eigen::Isometry3d& motion, double s) {
  const Eigen::Quaterniond q(motion.linear());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond::Identity().slerp(s, q).toRotationMatrix();
  T.translation() = s * motion.translation();
  return T;
}

void deskew(std::vector<Feature>& features, const Eigen::Isometry3d& motion, double duration_s) {
  const Eigen::Quaterniond q(motion.linear());
  const double inv_duration = duration_s > 0 ? 1.0 / duration_s : 0.0;
  for (Feature& f : features) {
    const double s = static_cast<double>(f.time_offset_s) * inv_duration;
    f.p = Eigen::Quaterniond::Identity().slerp(s, q) * f.raw + s * motion.translation();
  }
}

void deskew(FeatureSet& set, const Eigen::Isometry3d& motion, double duration_s) {
  for (std::vector<Feature>* list : set.lists()) deskew(*list, motion, duration_s);
}

}  // namespace deckloc::est::lo
