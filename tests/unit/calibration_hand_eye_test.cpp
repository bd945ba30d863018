// Hand-eye calibration (paper §2.1, eq. 1, A X = X B): recovery of a known X from noisy synthetic
// motions, the observability report under planar taxiing, rejection of outlier pairs by the
// robust loss, and the time alignment that makes the pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "calibration_hand_eye_motions.hpp"
#include "estimation/calibration/hand_eye_calibration.hpp"
#include "estimation/calibration/motion_pair_window.hpp"
#include "estimation/calibration/stamped_pose_interpolation.hpp"

namespace deckloc::est::calib {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Per-axis error, camera frame: translation (m), rotation vector of R_est R_true^T (rad).
Eigen::Matrix<double, 6, 1> error_of(const Isometry3& estimate, const Isometry3& truth) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = estimate.translation() - truth.translation();
  const Eigen::AngleAxisd aa(estimate.linear() * truth.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

// Config whose noise model matches the synthetic noise: each residual sums the noise of A and B.
HandEyeConfig matched_config(const test::MotionNoise& noise) {
  HandEyeConfig c;
  c.rotation_sigma_rad = std::sqrt(2.0) * noise.rotation_sigma_rad;
  c.translation_sigma_m = std::sqrt(2.0) * noise.translation_sigma_m;
  return c;
}

// A guess 10 cm / 3 degrees off the truth, as the prior.
Isometry3 perturbed(const Isometry3& X) {
  return test::make_pose(Eigen::Vector3d(0.06, -0.06, 0.05), Eigen::Vector3d(1, -1, 1).normalized() * 3.0 * kDeg) * X;
}

TEST(HandEye, RecoversKnownExtrinsicFromNoisyGeneralMotions) {
  const Isometry3 X = test::example_T_camera_lidar();
  const test::MotionNoise noise;  // 1 mrad, 5 mm per motion on each odometry
  for (unsigned seed : {1u, 2u, 3u}) {
    test::MotionSpec spec;
    spec.seed = seed;
    const auto pairs = test::synthetic_motion_pairs(X, spec, noise);
    const HandEyeResult r = calibrate_hand_eye(pairs, perturbed(X), matched_config(noise));
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_TRUE(r.initial_from_opencv);
    const auto e = error_of(r.T_camera_lidar, X);
    const auto e0 = error_of(r.initial_T_camera_lidar, X);
    std::printf("seed %u: error t [%+.4f %+.4f %+.4f] m r [%+.3f %+.3f %+.3f] deg (OpenCV t %.4f m r %.3f deg), "
                "std t %.4f m r %.3f deg, %d iterations\n",
                seed, e[0], e[1], e[2], e[3] / kDeg, e[4] / kDeg, e[5] / kDeg, e0.head<3>().norm(),
                e0.tail<3>().norm() / kDeg, std::sqrt(r.covariance.diagonal().head<3>().maxCoeff()),
                std::sqrt(r.covariance.diagonal().tail<3>().maxCoeff()) / kDeg, r.iterations);
    // Bound: 40 motions of up to 0.3 rad per axis with 5 mm / 1 mrad noise on each odometry give
    // ~6 mm / 0.06 degree standard deviations per axis (the reported covariance; measured errors
    // up to 10 mm / 0.07 degrees over the three seeds); 2 cm and 0.2 degrees are > 3 sigma.
    EXPECT_LT(e.head<3>().cwiseAbs().maxCoeff(), 0.02);
    EXPECT_LT(e.tail<3>().cwiseAbs().maxCoeff(), 0.2 * kDeg);
    // The reported covariance is honest: every axis within 4 of its sigmas.
    for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(e[i]), 4.0 * std::sqrt(r.covariance(i, i))) << "axis " << i;
    EXPECT_FALSE(r.observability.any_weak()) << r.observability.describe();
    EXPECT_EQ(r.outliers, 0);
  }
}

TEST(HandEye, PlanarTaxiingFlagsTranslationAlongTheYawAxis) {
  const Isometry3 X = test::example_T_camera_lidar();
  const test::MotionNoise noise;
  test::MotionSpec spec;
  // Yaw turns of up to 23 degrees per motion (manoeuvring on deck), forward travel, 0.03 degree /
  // 2 mm shake. With gentler turns (<= 9 degrees) the horizontal lever arm is weak too: ~1.7 cm
  // standard deviation from 40 motions with this noise.
  spec.planar = true;
  spec.pairs = 60;
  spec.max_yaw_rad = 0.4;
  const auto pairs = test::synthetic_motion_pairs(X, spec, noise);
  const HandEyeResult r = calibrate_hand_eye(pairs, perturbed(X), matched_config(noise));
  ASSERT_TRUE(r.ok()) << r.message;
  std::printf("planar: %s\n", r.observability.describe().c_str());
  const auto& t = r.observability.translation;
  EXPECT_FALSE(t[0].weak);
  EXPECT_FALSE(t[1].weak);
  ASSERT_TRUE(t[2].weak);
  EXPECT_GT(std::abs(t[2].axis_lidar.z()), 0.95) << "weakest translation is along lidar z (the yaw axis)";
  EXPECT_EQ(lidar_axis_name(t[2].axis_lidar), "lidar z (up)");
  // The singular values separate by orders of magnitude: the shake barely tilts the rotations.
  EXPECT_GT(t[0].singular_value, 20.0 * t[2].singular_value);
  // Rotation is still observed: t_A = R_X t_B with forward travel and turns fixes every axis.
  for (const ObservedDirection& d : r.observability.rotation) EXPECT_FALSE(d.weak) << r.observability.describe();

  // The observed part is recovered. The height is set by the prior and the motions' noise
  // together, and the covariance (prior included) says so: its standard deviation there is tens
  // of centimetres and the error lies within it.
  const Eigen::Vector3d t_err_lidar = X.linear().transpose() * (r.T_camera_lidar.translation() - X.translation());
  EXPECT_LT(std::abs(t_err_lidar.x()), 0.01);
  EXPECT_LT(std::abs(t_err_lidar.y()), 0.01);
  EXPECT_LT(error_of(r.T_camera_lidar, X).tail<3>().cwiseAbs().maxCoeff(), 0.2 * kDeg);
  const Eigen::Vector3d z_camera = X.linear() * Eigen::Vector3d::UnitZ();
  const double z_std = std::sqrt(z_camera.transpose() * r.covariance.topLeftCorner<3, 3>() * z_camera);
  std::printf("planar: error along lidar z %.3f m, reported std %.3f m (prior %.2f m)\n", t_err_lidar.z(), z_std,
              HandEyeConfig{}.prior_translation_sigma_m);
  EXPECT_GT(z_std, 0.2);
  EXPECT_LT(std::abs(t_err_lidar.z()), 3.0 * z_std);
}

TEST(HandEye, RobustLossRejectsOutlierPairs) {
  const Isometry3 X = test::example_T_camera_lidar();
  const test::MotionNoise noise;
  test::MotionSpec spec;
  spec.pairs = 50;
  auto pairs = test::synthetic_motion_pairs(X, spec, noise);
  // Every fifth pair is an odometry failure: 10 degrees and 40 cm wrong on the lidar side.
  std::vector<bool> corrupted(pairs.size(), false);
  for (std::size_t i = 2; i < pairs.size(); i += 5) {
    pairs[i].B_lidar = test::make_pose(Eigen::Vector3d(0.4, -0.1, 0.1), Eigen::Vector3d(0, 0.1, 0.15)) * pairs[i].B_lidar;
    corrupted[i] = true;
  }
  const HandEyeResult r = calibrate_hand_eye(pairs, perturbed(X), matched_config(noise));
  ASSERT_TRUE(r.ok()) << r.message;
  const auto e = error_of(r.T_camera_lidar, X);
  const auto e0 = error_of(r.initial_T_camera_lidar, X);
  std::printf("20%% outliers: error t %.4f m r %.3f deg (OpenCV start t %.4f m r %.3f deg), %d outliers\n",
              e.head<3>().cwiseAbs().maxCoeff(), e.tail<3>().cwiseAbs().maxCoeff() / kDeg, e0.head<3>().norm(),
              e0.tail<3>().norm() / kDeg, r.outliers);
  EXPECT_LT(e.head<3>().cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT(e.tail<3>().cwiseAbs().maxCoeff(), 0.1 * kDeg);
  int flagged_clean = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (corrupted[i]) {
      EXPECT_LT(r.pair_weights[i], 0.01) << "pair " << i;
    } else if (r.pair_weights[i] < 0.1) {
      ++flagged_clean;
    }
  }
  EXPECT_EQ(flagged_clean, 0);
  EXPECT_EQ(r.outliers, 10);
  // Without the outliers' weight the linear start alone was worse than the refined estimate.
  EXPECT_GT(e0.head<3>().norm(), e.head<3>().norm());
}

TEST(HandEye, RefusesTooFewPairsAndNonFiniteMotions) {
  const Isometry3 X = test::example_T_camera_lidar();
  test::MotionSpec spec;
  spec.pairs = 3;
  auto pairs = test::synthetic_motion_pairs(X, spec, {});
  HandEyeResult r = calibrate_hand_eye(pairs, X);
  EXPECT_EQ(r.status, HandEyeStatus::kTooFewPairs);
  EXPECT_TRUE(r.T_camera_lidar.isApprox(X));
  spec.pairs = 10;
  pairs = test::synthetic_motion_pairs(X, spec, {});
  pairs[4].B_lidar.translation().x() = std::nan("");
  r = calibrate_hand_eye(pairs, X);
  EXPECT_EQ(r.status, HandEyeStatus::kInvalidInput);
  EXPECT_NE(r.message.find("pair 4"), std::string::npos) << r.message;
}

// A sensor moving with constant velocity and turn rate, sampled at `rate_hz` from t0.
std::vector<StampedPose> trajectory(const Isometry3& T_body_sensor, double rate_hz, double t0_s, double duration_s) {
  std::vector<StampedPose> poses;
  for (double t = t0_s; t <= t0_s + duration_s + 1e-9; t += 1.0 / rate_hz) {
    const Isometry3 T_world_body = test::make_pose(Eigen::Vector3d(2.0 * t, 0.3 * t * t, 0.0),
                                                   Eigen::Vector3d(0.01 * std::sin(t), 0.02 * t, 0.2 * t));
    poses.push_back({static_cast<std::int64_t>(std::llround(t * 1e9)), T_world_body * T_body_sensor});
  }
  return poses;
}

TEST(MotionPairing, InterpolatesBetweenSamplesAndRefusesGaps) {
  std::vector<StampedPose> poses = {{0, Isometry3::Identity()},
                                    {100'000'000, test::make_pose(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 0.2))},
                                    {900'000'000, Isometry3::Identity()}};
  const auto mid = interpolate_pose(poses, 25'000'000, 0.25);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->translation().x(), 0.25, 1e-12);
  EXPECT_NEAR(rotation_angle(*mid), 0.05, 1e-12);  // slerp: a quarter of the way
  EXPECT_FALSE(interpolate_pose(poses, 500'000'000, 0.25).has_value()) << "0.8 s gap";
  EXPECT_FALSE(interpolate_pose(poses, -1, 0.25).has_value());
  EXPECT_FALSE(interpolate_pose(poses, 900'000'001, 0.25).has_value());
  EXPECT_TRUE(interpolate_pose(poses, 900'000'000, 0.25).has_value()) << "exactly on a sample";
}

TEST(MotionPairing, PairsFromTwoOdometriesSatisfyAxEqualsXb) {
  // The camera at 30 Hz and the lidar at 10 Hz, offset by 13 ms: the camera's poses are
  // interpolated to the lidar's stamps; the interpolation error is the only error.
  const Isometry3 X = test::example_T_camera_lidar();  // T_camera_lidar
  const Isometry3 T_body_lidar = test::make_pose(Eigen::Vector3d(1.0, 0.0, 2.0), Eigen::Vector3d::Zero());
  const Isometry3 T_body_camera = T_body_lidar * X.inverse();
  const auto camera = trajectory(T_body_camera, 30.0, 0.0, 6.0);
  const auto lidar = trajectory(T_body_lidar, 10.0, 0.013, 5.9);
  MotionPairingConfig pc;
  pc.min_span_s = 0.5;
  const auto pairs = make_motion_pairs(camera, lidar, pc);
  ASSERT_GE(pairs.size(), 10u);
  for (const MotionPair& p : pairs) {
    EXPECT_GE(p.t1_ns - p.t0_ns, 500'000'000);
    const Isometry3 lhs = p.A_camera * X, rhs = X * p.B_lidar;
    EXPECT_LT((lhs.translation() - rhs.translation()).norm(), 2e-3);
    EXPECT_LT(rotation_angle(lhs.inverse() * rhs), 1e-4);
  }
  // And they calibrate: X back to a few millimetres from a guess 10 cm / 3 degrees off.
  HandEyeConfig c;
  c.rotation_sigma_rad = 1e-4;
  c.translation_sigma_m = 1e-3;
  const HandEyeResult r = calibrate_hand_eye(pairs, perturbed(X), c);
  ASSERT_TRUE(r.ok());
  EXPECT_LT(error_of(r.T_camera_lidar, X).head<3>().norm(), 0.01) << r.observability.describe();
}

TEST(MotionPairWindow, KeepsTheNewestPairsOldestFirst) {
  MotionPairWindow w(3);
  std::vector<MotionPair> out;
  for (int i = 0; i < 5; ++i) {
    MotionPair p;
    p.t0_ns = i;
    w.push(p);
  }
  EXPECT_EQ(w.size(), 3u);
  w.copy_to(out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].t0_ns, 2);
  EXPECT_EQ(out[2].t0_ns, 4);
  w.clear();
  w.copy_to(out);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace deckloc::est::calib
