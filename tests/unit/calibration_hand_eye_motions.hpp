#pragma once
// Synthetic motion pairs for the hand-eye tests and benchmark: a lidar that moves, a camera rigid
// to it by a known X = T_camera_lidar, A = X B X^-1 exactly, then odometry noise on both.
#include <cmath>
#include <random>
#include <vector>

#include "estimation/calibration/motion_pair.hpp"
#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::test {

inline Eigen::Isometry3d make_pose(const Eigen::Vector3d& t, const Eigen::Vector3d& rotation_vector) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const double a = rotation_vector.norm();
  if (a > 0.0) T.linear() = Eigen::AngleAxisd(a, rotation_vector / a).toRotationMatrix();
  T.translation() = t;
  return T;
}

// A camera-lidar extrinsic of the deck rig's shape: camera optical axes from lidar axes (camera
// z = lidar x, camera x = -lidar y, camera y = -lidar z), a little off, and a lever arm.
inline Eigen::Isometry3d example_T_camera_lidar() {
  Eigen::Matrix3d R_camera_lidar;
  R_camera_lidar << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.03, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix() * R_camera_lidar;
  X.translation() = Eigen::Vector3d(0.12, 0.35, -0.20);
  return X;
}

struct MotionNoise {
  double rotation_sigma_rad = 0.001;
  double translation_sigma_m = 0.005;
};

// Lidar motions B in the lidar frame (x forward, y left, z up). `planar`: taxiing - yaw turns up to
// `max_yaw_rad`, forward travel 0.5-1.5 m, and a shake of `shake_rad` (1 sigma) about roll and
// pitch and `shake_m` of heave; otherwise every axis rotates up to 0.3 rad.
struct MotionSpec {
  int pairs = 40;
  bool planar = false;
  double max_yaw_rad = 0.15;
  double shake_rad = 0.0005;
  double shake_m = 0.002;
  unsigned seed = 1;
};

inline std::vector<est::calib::MotionPair> synthetic_motion_pairs(const Eigen::Isometry3d& X, const MotionSpec& spec,
                                                                  const MotionNoise& noise) {
  std::mt19937 rng(spec.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  auto gauss3 = [&](double s) { return Eigen::Vector3d(s * n(rng), s * n(rng), s * n(rng)); };
  std::vector<est::calib::MotionPair> pairs;
  for (int k = 0; k < spec.pairs; ++k) {
    Eigen::Isometry3d B;
    if (spec.planar) {
      const Eigen::Vector3d w(spec.shake_rad * n(rng), spec.shake_rad * n(rng), spec.max_yaw_rad * u(rng));
      const Eigen::Vector3d t(1.0 + 0.5 * u(rng), 0.1 * u(rng), spec.shake_m * n(rng));
      B = make_pose(t, w);
    } else {
      B = make_pose(Eigen::Vector3d(u(rng), u(rng), u(rng)), 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
    }
    const Eigen::Isometry3d A = X * B * X.inverse();
    est::calib::MotionPair p;
    p.A_camera = make_pose(gauss3(noise.translation_sigma_m), gauss3(noise.rotation_sigma_rad)) * A;
    p.B_lidar = make_pose(gauss3(noise.translation_sigma_m), gauss3(noise.rotation_sigma_rad)) * B;
    p.t0_ns = static_cast<std::int64_t>(k) * 500'000'000;
    p.t1_ns = p.t0_ns + 500'000'000;
    pairs.push_back(p);
  }
  return pairs;
}

}  // namespace deckloc::test
