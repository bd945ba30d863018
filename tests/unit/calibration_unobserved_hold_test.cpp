// Unobserved directions of the extrinsic are held (unobserved_direction_hold.hpp), and a mount's
// uncertainty keeps the camera's centre when its rotation is corrected (mount_covariance()).
#include <gtest/gtest.h>

#include "calibration_hand_eye_motions.hpp"
#include "estimation/calibration/extrinsic_tracker.hpp"
#include "estimation/calibration/mutual_information_calibration.hpp"
#include "estimation/calibration/unobserved_direction_hold.hpp"

namespace deckloc {
namespace {

namespace ca = est::calib;

// An observability report: every direction observed to 1 mm / 0.01 rad but translation along
// camera x (std 0.3 m) and rotation about camera z (0.1 rad).
ca::HandEyeObservability report() {
  ca::HandEyeObservability o;
  for (int k = 0; k < 3; ++k) {
    o.translation[k].axis_camera = Eigen::Vector3d::Unit(k);
    o.translation[k].std_dev = k == 0 ? 0.3 : 0.001;
    o.rotation[k].axis_camera = Eigen::Vector3d::Unit(k);
    o.rotation[k].std_dev = k == 2 ? 0.1 : 0.0001;
  }
  return o;
}

ca::ExtrinsicEstimate measurement_at(const Eigen::Isometry3d& T) {
  ca::ExtrinsicEstimate z;
  z.T_camera_lidar = T;
  z.covariance = 1e-6 * ca::Matrix6::Identity();
  z.valid = true;
  return z;
}

TEST(UnobservedHold, OnlyTheUnobservedDirectionsLoseTheirInformation) {
  const ca::ExtrinsicEstimate z = measurement_at(test::example_T_camera_lidar());
  ca::HeldDirections held;
  const ca::ExtrinsicEstimate h = ca::hold_unobserved_directions(z, report(), {}, &held);
  EXPECT_EQ(held.translation, 1);
  EXPECT_EQ(held.rotation, 1);
  EXPECT_GT(h.covariance(0, 0), 1e5);
  EXPECT_GT(h.covariance(5, 5), 1e5);
  for (int i : {1, 2, 3, 4}) EXPECT_DOUBLE_EQ(h.covariance(i, i), 1e-6);
  EXPECT_TRUE(h.T_camera_lidar.isApprox(z.T_camera_lidar));
  // Off: nothing held.
  const ca::ExtrinsicEstimate off = ca::hold_unobserved_directions(z, report(), {0.0, 0.0}, &held);
  EXPECT_EQ(held.translation + held.rotation, 0);
  EXPECT_TRUE(off.covariance.isApprox(z.covariance));
}

TEST(UnobservedHold, TheTrackerKeepsItsValueAlongAHeldDirection) {
  const Eigen::Isometry3d X = test::example_T_camera_lidar();
  ca::ExtrinsicEstimate start;
  start.T_camera_lidar = X;
  start.covariance = 1e-4 * ca::Matrix6::Identity();  // 1 cm, 0.6 degrees
  start.valid = true;
  ca::ExtrinsicTracker tracker(start, {});
  // The solve says 20 cm along camera x (unobserved) and 5 mm along y (observed).
  const Eigen::Isometry3d off =
      ca::perturbed_extrinsic(X, (ca::Vector6() << 0.2, 0.005, 0, 0, 0, 0).finished());
  const ca::ExtrinsicEstimate z = ca::hold_unobserved_directions(measurement_at(off), report(), {});
  for (int k = 0; k < 5; ++k) tracker.update(z);
  const ca::Vector6 e = ca::extrinsic_difference(tracker.state().estimate.T_camera_lidar, X);
  EXPECT_LT(std::abs(e[0]), 1e-6) << e.transpose();
  EXPECT_NEAR(e[1], 0.005, 1e-4) << e.transpose();
  EXPECT_EQ(tracker.state().changes_detected, 0);  // the 20 cm is no evidence of a change either
}

TEST(MountCovariance, ARotationAboutTheCameraCentreKeepsTheCentre) {
  Eigen::Isometry3d X = test::example_T_camera_lidar();
  X.translation() = -X.linear() * Eigen::Vector3d(5.0, 0.0, -1.6);  // the deck rig's lever
  // Known centre, uncertain orientation: the covariance lies along dt = -[t]x dw only.
  const ca::Matrix6 P = ca::mount_covariance(X, 0.0, 0.01);
  const Eigen::Vector3d t = X.translation();
  Eigen::Matrix<double, 3, 6> M;
  M << Eigen::Matrix3d::Identity(), est::skew(t);
  EXPECT_LT((M * P * M.transpose()).norm(), 1e-12);
  EXPECT_NEAR(P(3, 3), 1e-4, 1e-12);
  // A tracker starting from it and told the rotation alone turns the camera about its centre.
  ca::ExtrinsicEstimate start{X, ca::mount_covariance(X, 0.05, 0.01), true};
  ca::ExtrinsicTrackerConfig cfg;
  cfg.process_translation_sigma_m = cfg.process_rotation_sigma_rad = 0.0;
  ca::ExtrinsicTracker tracker(start, cfg);
  ca::ExtrinsicEstimate z = measurement_at(
      ca::perturbed_extrinsic(X, (ca::Vector6() << 0, 0, 0, 0.005, -0.004, 0).finished()));
  z.covariance.topLeftCorner<3, 3>() *= 1e12;  // nothing known of the translation
  tracker.update(z);
  const Eigen::Isometry3d& T = tracker.state().estimate.T_camera_lidar;
  EXPECT_LT((ca::camera_centre_in_lidar(T) - ca::camera_centre_in_lidar(X)).norm(),
            2e-4);  // second order: 5 m x (6.4 mrad)^2 / 2 = 0.1 mm
  EXPECT_NEAR(ca::extrinsic_difference(T, X)[3], 0.005, 1e-4);
}

}  // namespace
}  // namespace deckloc
