// Fusion of the hand-eye and MI extrinsics (paper eqs. 8-9, and per degree of freedom by
// information), and smoothing over time with change detection.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "calibration_hand_eye_motions.hpp"
#include "calibration_test_scene.hpp"
#include "estimation/calibration/calibration_fusion.hpp"
#include "estimation/calibration/extrinsic_tracker.hpp"
#include "estimation/calibration/hand_eye_calibration.hpp"
#include "estimation/calibration/mutual_information_calibration.hpp"
#include "estimation/calibration/mutual_information_covariance.hpp"

namespace deckloc::est::calib {
namespace {

constexpr double kDeg = M_PI / 180.0;

Vector6 vec6(double a, double b, double c, double d, double e, double f) {
  Vector6 x;
  x << a, b, c, d, e, f;
  return x;
}

Matrix6 diag_cov(const Vector6& sigma) { return sigma.cwiseProduct(sigma).asDiagonal(); }

ExtrinsicEstimate estimate(const Isometry3& T, const Vector6& sigma) { return {T, diag_cov(sigma), true}; }

TEST(PaperFusion, AlphaFollowsTheFeatureCount) {
  EXPECT_EQ(paper_alpha(500), 0.5);
  EXPECT_EQ(paper_alpha(50), 0.0);
  PaperFusionConfig c;
  c.feature_threshold = 20;
  EXPECT_EQ(paper_alpha(50, c), 0.5);
}

TEST(PaperFusion, BlendsAlongTheGeodesic) {
  const Isometry3 X = test::example_T_camera_lidar();
  const Vector6 d = vec6(0.04, -0.02, 0.06, 0.01, -0.02, 0.03);
  const ExtrinsicEstimate mi = estimate(X, Vector6::Constant(0.01));
  const ExtrinsicEstimate he = estimate(perturbed_extrinsic(X, d), Vector6::Constant(0.01));
  const ExtrinsicEstimate half = fuse_paper(he, mi, 0.5);
  EXPECT_TRUE(extrinsic_difference(half.T_camera_lidar, X).isApprox(0.5 * d, 1e-9));
  EXPECT_TRUE(fuse_paper(he, mi, 0.0).T_camera_lidar.isApprox(X));
  EXPECT_TRUE(fuse_paper(he, mi, 1.0).T_camera_lidar.isApprox(he.T_camera_lidar, 1e-9));
  ExtrinsicEstimate invalid = he;
  invalid.valid = false;
  EXPECT_TRUE(fuse_paper(invalid, mi, 0.5).T_camera_lidar.isApprox(X));
}

TEST(InformationFusion, EachAxisComesFromTheMethodThatObservesIt) {
  const Isometry3 X = test::example_T_camera_lidar();
  // Hand-eye under planar taxiing: translation along camera y (here the yaw axis) unknown (1 m);
  // MI is poor in rotation about camera z but good on translation.
  const Vector6 he_err = vec6(0.002, 0.30, -0.001, 0.0005, -0.0005, 0.0008);
  const Vector6 mi_err = vec6(-0.01, 0.005, 0.012, 0.002, 0.003, -0.02);
  const ExtrinsicEstimate he = estimate(perturbed_extrinsic(X, he_err), vec6(0.003, 1.0, 0.003, 0.001, 0.001, 0.001));
  const ExtrinsicEstimate mi = estimate(perturbed_extrinsic(X, mi_err), vec6(0.01, 0.01, 0.01, 0.003, 0.003, 0.05));
  const ExtrinsicEstimate f = fuse_by_information(he, mi);
  const Vector6 e = extrinsic_difference(f.T_camera_lidar, X);
  EXPECT_NEAR(e[1], mi_err[1], 0.001) << "the yaw-axis translation comes from MI";
  EXPECT_NEAR(e[5], he_err[5], 0.0002) << "rotation about camera z comes from hand-eye";
  EXPECT_LT(std::abs(e[0]), 0.003);
  EXPECT_LT(std::abs(e[1]), 0.006);
  // Fused variance no larger than either input's on any axis.
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(f.covariance(i, i), he.covariance(i, i) * (1 + 1e-9));
    EXPECT_LE(f.covariance(i, i), mi.covariance(i, i) * (1 + 1e-9));
  }
  // The paper's fixed alpha = 0.5 takes half of hand-eye's 30 cm error on that axis.
  const Vector6 e_paper = extrinsic_difference(fuse_paper(he, mi, 0.5).T_camera_lidar, X);
  EXPECT_GT(std::abs(e_paper[1]), 0.1);
}

TEST(InformationFusion, PlanarHandEyeTakesTheYawAxisHeightFromMutualInformation) {
  // Hand-eye from planar taxiing (the height along the lidar's yaw axis unobserved, held by its
  // 50 cm prior from a guess 5 cm off there) fused with an MI estimate that knows the height to
  // 1 cm but is 1 degree off in rotation: the fused estimate takes each from the one that knows it.
  const Isometry3 X = test::example_T_camera_lidar();
  test::MotionSpec spec;
  spec.planar = true;
  spec.pairs = 60;
  spec.max_yaw_rad = 0.4;
  const test::MotionNoise noise;
  HandEyeConfig c;
  c.rotation_sigma_rad = std::sqrt(2.0) * noise.rotation_sigma_rad;
  c.translation_sigma_m = std::sqrt(2.0) * noise.translation_sigma_m;
  const Eigen::Vector3d up_camera = X.linear() * Eigen::Vector3d::UnitZ();
  Vector6 guess_off = Vector6::Zero();
  guess_off.head<3>() = 0.05 * up_camera;
  const HandEyeResult he = calibrate_hand_eye(test::synthetic_motion_pairs(X, spec, noise), perturbed_extrinsic(X, guess_off), c);
  ASSERT_TRUE(he.ok());
  ASSERT_TRUE(he.observability.any_weak());
  Vector6 mi_off;
  mi_off << 0.004, -0.006, 0.005, 0.6 * kDeg, -0.6 * kDeg, 0.6 * kDeg;
  MutualInformationResult mi;
  mi.status = CalibrationStatus::kConverged;
  mi.T_camera_lidar = perturbed_extrinsic(X, mi_off);
  const ExtrinsicEstimate fused =
      fuse_by_information(estimate_of(he), estimate_of(mi, diag_cov(vec6(0.01, 0.01, 0.01, 0.01, 0.01, 0.01))));
  const Vector6 e = extrinsic_difference(fused.T_camera_lidar, X);
  const Vector6 e_he = extrinsic_difference(he.T_camera_lidar, X);
  std::printf("height error: hand-eye %.4f m, fused %.4f m; rotation error: MI %.3f deg, fused %.3f deg\n",
              e_he.head<3>().dot(up_camera), e.head<3>().dot(up_camera), mi_off.tail<3>().norm() / kDeg,
              e.tail<3>().norm() / kDeg);
  EXPECT_LT(std::abs(e.head<3>().dot(up_camera)), 0.012);
  EXPECT_LT(e.head<3>().cwiseAbs().maxCoeff(), 0.012);
  EXPECT_LT(e.tail<3>().cwiseAbs().maxCoeff(), 0.2 * kDeg);
}

TEST(MutualInformationCovariance, CurvedAtTheSyntheticPeakOnEveryAxis) {
  const std::vector<CalibrationFrame> frames = {{test::PaintedCorner::image(), test::PaintedCorner::scan()}};
  const MutualInformationConfig mi;
  const Matrix6 cov = mutual_information_covariance(frames, test::PaintedCorner::intrinsics(),
                                                    test::PaintedCorner::true_T_camera_lidar(), mi);
  const MutualInformationCovarianceConfig c;
  for (int i = 0; i < 6; ++i) {
    EXPECT_GT(cov(i, i), 0.0);
    EXPECT_LT(cov(i, i), 0.1 * (i < 3 ? c.unobserved_translation_variance_m2 : c.unobserved_rotation_variance_rad2))
        << "axis " << i << " not curved";
  }
  // Refused input: the unobserved variances.
  const Matrix6 none = mutual_information_covariance({}, test::PaintedCorner::intrinsics(),
                                                     test::PaintedCorner::true_T_camera_lidar(), mi);
  EXPECT_EQ(none(0, 0), c.unobserved_translation_variance_m2);
}

class Tracker : public ::testing::Test {
 protected:
  // A measurement of `truth` with noise of `sigma_` per axis and that covariance.
  ExtrinsicEstimate noisy(const Isometry3& truth) {
    Vector6 n;
    for (int i = 0; i < 6; ++i) n[i] = sigma_[i] * gauss_(rng_);
    return estimate(perturbed_extrinsic(truth, n), sigma_);
  }
  std::mt19937 rng_{7};
  std::normal_distribution<double> gauss_{0.0, 1.0};
  Vector6 sigma_ = vec6(0.01, 0.01, 0.01, 0.2 * kDeg, 0.2 * kDeg, 0.2 * kDeg);
  Isometry3 X_ = test::example_T_camera_lidar();
};

TEST_F(Tracker, AveragesNoiseAndFollowsAMountShiftQuickly) {
  ExtrinsicTracker tracker(estimate(perturbed_extrinsic(X_, vec6(0.1, 0, 0, 0, 0, 0.05)), Vector6::Constant(0.3)));
  for (int k = 0; k < 40; ++k) tracker.update(noisy(X_));
  ExtrinsicState s = tracker.state();
  Vector6 e = extrinsic_difference(s.estimate.T_camera_lidar, X_);
  // Averaged: well inside one measurement's noise, and no change was seen in noise.
  EXPECT_LT(e.head<3>().cwiseAbs().maxCoeff(), 0.006);
  EXPECT_LT(e.tail<3>().cwiseAbs().maxCoeff(), 0.1 * kDeg);
  EXPECT_EQ(s.changes_detected, 0);
  EXPECT_EQ(s.status, ExtrinsicStatus::kConverged);

  // A 5 cm / 2 degree mount knock (issue 6's extrinsic_shift).
  const Isometry3 shifted = perturbed_extrinsic(X_, vec6(0.03, -0.03, 0.029, 1.2 * kDeg, -1.2 * kDeg, 1.1 * kDeg));
  int updates_to_follow = -1;
  for (int k = 0; k < 20; ++k) {
    s = tracker.update(noisy(shifted));
    e = extrinsic_difference(s.estimate.T_camera_lidar, shifted);
    if (updates_to_follow < 0 && e.head<3>().cwiseAbs().maxCoeff() < 0.01 && e.tail<3>().cwiseAbs().maxCoeff() < 0.2 * kDeg) {
      updates_to_follow = k + 1;
    }
    if (k == 1) {
      EXPECT_EQ(s.changes_detected, 1) << "detected at the second measurement off the gate";
    }
  }
  EXPECT_EQ(s.changes_detected, 1);
  ASSERT_GT(updates_to_follow, 0);
  // The measurements' own noise equals the bounds, so it takes a few of them averaged (6 with this
  // seed); issue 6 asks for <= 10 s, i.e. 10 updates of a 1 Hz calibration.
  std::printf("back within 1 cm / 0.2 degrees after %d updates\n", updates_to_follow);
  EXPECT_LE(updates_to_follow, 10);
  EXPECT_EQ(s.status, ExtrinsicStatus::kConverged);
}

TEST_F(Tracker, DoesNotFollowASingleOutlier) {
  ExtrinsicTracker tracker(estimate(X_, Vector6::Constant(0.3)));
  for (int k = 0; k < 20; ++k) tracker.update(noisy(X_));
  const Isometry3 before = tracker.state().estimate.T_camera_lidar;
  const ExtrinsicState& s = tracker.update(estimate(perturbed_extrinsic(X_, vec6(0.2, 0, 0, 0, 0.05, 0)), sigma_));
  EXPECT_EQ(s.rejected, 1);
  EXPECT_EQ(s.changes_detected, 0);
  EXPECT_TRUE(s.estimate.T_camera_lidar.isApprox(before));
  tracker.update(noisy(X_));
  EXPECT_EQ(tracker.state().changes_detected, 0);
}

TEST_F(Tracker, ReportsAxesThatStayUnobserved) {
  ExtrinsicTracker tracker(estimate(X_, Vector6::Constant(0.3)));
  sigma_[2] = 0.5;  // translation along camera z never determined
  for (int k = 0; k < 15; ++k) tracker.update(noisy(X_));
  EXPECT_EQ(tracker.state().status, ExtrinsicStatus::kUnobservableAxes);
}

}  // namespace
}  // namespace deckloc::est::calib
