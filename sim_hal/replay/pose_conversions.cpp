#include "sim_hal/replay/pose_conversions.hpp"

#include <Eigen/SVD>

namespace deckloc::sim {

Eigen::Isometry3d isometry_from_pose(const hal::Pose3& pose) {
  const auto& q = pose.quaternion_xyzw;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.translation[0], pose.translation[1], pose.translation[2]);
  return T;
}

hal::Pose3 pose_from_isometry(const Eigen::Isometry3d& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  hal::Pose3 pose;
  pose.translation = {T.translation().x(), T.translation().y(), T.translation().z()};
  pose.quaternion_xyzw = {q.x(), q.y(), q.z(), q.w()};
  return pose;
}

namespace {

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  // Keep det = +1: a reflection is never a valid rotation.
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

}  // namespace

Eigen::Isometry3d isometry_from_kitti(const KittiMatrix3x4& m) {
  Eigen::Matrix3d R;
  R << m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10];
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = nearest_rotation(R);
  T.translation() = Eigen::Vector3d(m[3], m[7], m[11]);
  return T;
}

KittiMatrix3x4 kitti_from_isometry(const Eigen::Isometry3d& T) {
  KittiMatrix3x4 m{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[static_cast<std::size_t>(4 * r + c)] = T.linear()(r, c);
    m[static_cast<std::size_t>(4 * r + 3)] = T.translation()(r);
  }
  return m;
}

}  // namespace deckloc::sim
