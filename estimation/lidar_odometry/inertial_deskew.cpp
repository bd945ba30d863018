#include "estimation/lidar_odometry/inertial_deskew.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace deckloc::est::lo {

bool InertialSweepProfile::build(const InertialSamples& samples, double start_s, double duration_s,
                                 const Eigen::Isometry3d& T_imu_lidar, double max_gap_s) {
  valid_ = false;
  if (!(duration_s > 0)) return false;
  const Eigen::Matrix3d R_il = T_imu_lidar.linear();
  const Eigen::Vector3d r_il = T_imu_lidar.translation();
  // Knot by knot: the rotation over each 1/(kKnots-1) of the sweep composed onto the last.
  Eigen::Matrix3d R_imu = Eigen::Matrix3d::Identity();
  const double step = duration_s / (kKnots - 1);
  for (int k = 0; k < kKnots; ++k) {
    if (k > 0) {
      Eigen::Matrix3d R_step;
      const double t0 = start_s + (k - 1) * step;
      if (!body_rotation(samples, t0, t0 + step, max_gap_s, R_step)) return false;
      R_imu = R_imu * R_step;
    }
    const std::size_t i = static_cast<std::size_t>(k);
    rotation_[i] = Eigen::Quaterniond(R_il.transpose() * R_imu * R_il).normalized();
  }
  lidar_position_ = R_il.transpose() * r_il;
  valid_ = true;
  return true;
}

Eigen::Vector3d InertialSweepProfile::constant_velocity_translation(const Eigen::Isometry3d& motion,
                                                                   const Eigen::Quaterniond& correction) const {
  const Eigen::Matrix3d R_end = (rotation_[kKnots - 1] * correction).toRotationMatrix();
  return motion.translation() - (R_end - Eigen::Matrix3d::Identity()) * lidar_position_;
}

Eigen::Isometry3d InertialSweepProfile::at(double s, const Eigen::Isometry3d& motion,
                                           const Eigen::Quaterniond& correction) const {
  return at(s, constant_velocity_translation(motion, correction), correction);
}

Eigen::Isometry3d InertialSweepProfile::at(double s, const Eigen::Vector3d& constant_velocity,
                                           const Eigen::Quaterniond& correction) const {
  const double u = std::clamp(s, 0.0, 1.0);
  const double x = u * (kKnots - 1);
  const int k = std::min(static_cast<int>(x), kKnots - 2);
  const double f = x - k;
  const std::size_t a = static_cast<std::size_t>(k), b = a + 1;
  const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();
  const Eigen::Matrix3d R =
      (rotation_[a].slerp(f, rotation_[b]) * identity.slerp(u, correction)).toRotationMatrix();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = (R - Eigen::Matrix3d::Identity()) * lidar_position_ + u * constant_velocity;
  return T;
}

namespace {

void deskew_features(std::vector<Feature>& features, const InertialSweepProfile& profile,
                     const Eigen::Vector3d& constant_velocity, const Eigen::Quaterniond& correction,
                     double inv_duration) {
  for (Feature& f : features) {
    const double s = static_cast<double>(f.time_offset_s) * inv_duration;
    f.p = profile.at(s, constant_velocity, correction) * f.raw;
  }
}

}  // namespace

void deskew(FeatureSet& set, const InertialSweepProfile& profile, const Eigen::Isometry3d& motion,
            const Eigen::Quaterniond& correction, double duration_s) {
  const double inv_duration = duration_s > 0 ? 1.0 / duration_s : 0.0;
  // Once per sweep, not per point: the part of the translation at constant velocity.
  const Eigen::Vector3d constant_velocity = profile.constant_velocity_translation(motion, correction);
  for (std::vector<Feature>* list : set.lists()) {
    deskew_features(*list, profile, constant_velocity, correction, inv_duration);
  }
}

}  // namespace deckloc::est::lo
