// Stereo visual odometry, back end: the motion-only optimisation of eqs. 10-11 on synthetic
// 2D-3D correspondences (exact, noisy, with gross outliers, with a coherently moving group like
// the sea), its covariance, its hand-differentiated residual, and the local bundle adjustment of
// eq. 12.
#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "estimation/geometry/rigid_transform.hpp"
#include "estimation/visual_odometry/local_bundle_adjustment.hpp"
#include "estimation/visual_odometry/pose_optimizer.hpp"
#include "estimation/visual_odometry/reprojection_residual.hpp"
#include "estimation/visual_odometry/stereo_reprojection_cost.hpp"

namespace deckloc::est::vo {
namespace {

constexpr double kPi = 3.14159265358979323846;

StereoIntrinsics deck_camera() {
  StereoIntrinsics K;
  K.fx = K.fy = 16.0e3 / 5.86;
  K.cx = 960.0;
  K.cy = 540.0;
  K.baseline_m = 0.07;
  return K;
}

Eigen::Isometry3d pose(double x, double y, double z, double rx, double ry, double rz) {
  return make_isometry(Eigen::Vector3d(x, y, z), Eigen::Quaterniond(rotation_from_rpy(rx, ry, rz)));
}

double translation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return rotation_angle(a.inverse() * b) * 180.0 / kPi;
}

// Points in view of T_w_c, 3-40 m deep, and their exact stereo observations.
std::vector<PoseObservation> observe(const StereoIntrinsics& K, const Eigen::Isometry3d& T_w_c, int n,
                                     std::mt19937& rng, double noise_px) {
  std::uniform_real_distribution<double> u(0, 1920), v(0, 1080), z(3.0, 40.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<PoseObservation> obs;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p_c = K.back_project(u(rng), v(rng), z(rng));
    const Eigen::Vector3d uvr = K.project(p_c);
    PoseObservation o;
    o.point_w = T_w_c * p_c;
    o.u = uvr.x() + noise_px * noise(rng);
    o.v = uvr.y() + noise_px * noise(rng);
    o.u_right = uvr.z() + noise_px * noise(rng);
    if (i % 5 == 4) o.u_right = -1.0;  // some left-only observations too
    obs.push_back(o);
  }
  return obs;
}

const Eigen::Isometry3d kTruth = pose(12.0, -3.0, 1.6, 0.02, -0.03, 0.4);
const Eigen::Isometry3d kGuessOffset = pose(0.10, -0.06, 0.05, 0.01, 0.02, -0.03);  // ~12 cm, ~2 deg

TEST(VisualOdometryPose, KnownMotionRecoveredFromExactCorrespondences) {
  const StereoIntrinsics K = deck_camera();
  std::mt19937 rng(3);
  const std::vector<PoseObservation> obs = observe(K, kTruth, 200, rng, 0.0);
  const PoseEstimate est = optimize_pose(K, obs, kTruth * kGuessOffset);
  EXPECT_TRUE(est.converged);
  EXPECT_EQ(est.inliers, 200);
  EXPECT_LT(translation_error(est.T_w_c, kTruth), 1e-3);
  EXPECT_LT(rotation_error_deg(est.T_w_c, kTruth), 0.01);
  // And the starting guess really was off: the optimiser did the work.
  EXPECT_GT(translation_error(kTruth * kGuessOffset, kTruth), 0.1);
}

TEST(VisualOdometryPose, FortyPercentOutliersRejected) {
  const StereoIntrinsics K = deck_camera();
  std::mt19937 rng(4);
  std::vector<PoseObservation> obs = observe(K, kTruth, 300, rng, 0.0);
  std::uniform_real_distribution<double> u(0, 1920), v(0, 1080), d(0.5, 60.0);
  std::vector<bool> is_outlier(obs.size(), false);
  for (std::size_t i = 0; i < obs.size(); i += 5) {
    for (std::size_t j = i; j < i + 2 && j < obs.size(); ++j) {  // 2 of every 5: 40 %
      obs[j].u = u(rng);
      obs[j].v = v(rng);
      if (obs[j].u_right >= 0.0) obs[j].u_right = obs[j].u - d(rng);
      is_outlier[j] = true;
    }
  }
  const PoseEstimate est = optimize_pose(K, obs, kTruth * kGuessOffset);
  EXPECT_LT(translation_error(est.T_w_c, kTruth), 1e-3);
  EXPECT_LT(rotation_error_deg(est.T_w_c, kTruth), 0.01);
  int wrong = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) wrong += est.inlier[i] == is_outlier[i];
  EXPECT_LE(wrong, 3);
  EXPECT_EQ(est.inliers, 180);
}

TEST(VisualOdometryPose, CoherentlyMovingGroupIsRejectedLikeTheSea) {
  // 30 % of the points belong to a surface that moved by itself between frames (the sea's
  // waves drifting by 0.4 m): a consistent second motion, not random noise.
  const StereoIntrinsics K = deck_camera();
  std::mt19937 rng(5);
  std::vector<PoseObservation> obs = observe(K, kTruth, 300, rng, 0.3);
  const Eigen::Vector3d drift(0.4, 0.25, 0.0);
  for (std::size_t i = 0; i < obs.size(); i += 10)
    for (std::size_t j = i; j < i + 3; ++j) obs[j].point_w += drift;  // where it was seen before
  const PoseEstimate est = optimize_pose(K, obs, kTruth * kGuessOffset);
  EXPECT_LT(translation_error(est.T_w_c, kTruth), 0.01);
  EXPECT_LT(rotation_error_deg(est.T_w_c, kTruth), 0.05);
  int moving_kept = 0;
  for (std::size_t i = 0; i < obs.size(); i += 10)
    for (std::size_t j = i; j < i + 3; ++j) moving_kept += est.inlier[j];
  EXPECT_LE(moving_kept, 5);
}

TEST(VisualOdometryPose, CovarianceMatchesTheScatterOfTheEstimates) {
  // With 1 px noise the Mahalanobis norm of the error under the reported covariance is
  // chi-square with 6 DoF: mean 6.
  const StereoIntrinsics K = deck_camera();
  std::mt19937 rng(6);
  double sum = 0.0;
  constexpr int kTrials = 40;
  for (int t = 0; t < kTrials; ++t) {
    const std::vector<PoseObservation> obs = observe(K, kTruth, 150, rng, 1.0);
    const PoseEstimate est = optimize_pose(K, obs, kTruth * kGuessOffset);
    ASSERT_GT(est.covariance.trace(), 0.0);
    // Right perturbation: truth = est * (Exp(dtheta), dt).
    const Eigen::Isometry3d delta = est.T_w_c.inverse() * kTruth;
    const Eigen::AngleAxisd aa(delta.linear());
    Eigen::Matrix<double, 6, 1> e;
    e << aa.axis() * aa.angle(), delta.translation();
    sum += e.dot(est.covariance.ldlt().solve(e));
  }
  const double mean = sum / kTrials;
  EXPECT_GT(mean, 3.5);
  EXPECT_LT(mean, 9.0);
}

TEST(VisualOdometryLocalBa, ReducesReprojectionErrorAndKeepsFixedKeyframesFixed) {
  const StereoIntrinsics K = deck_camera();
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  // Five keyframes along a taxi line, 60 points seen by all.
  std::vector<Eigen::Isometry3d> truth;
  for (int k = 0; k < 5; ++k) truth.push_back(pose(0.5 * k, 0.0, 0.0, 0.0, 0.0, 0.01 * k));
  std::uniform_real_distribution<double> x(-4, 4), y(-2, 2), z(8, 20);
  LocalBaProblem problem;
  problem.K = K;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 60; ++i) {
    points.emplace_back(x(rng), y(rng), z(rng));
    problem.points.push_back({i, 0, points.back() + 0.05 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng))});
  }
  LocalBaConfig config;
  config.local_keyframes = 3;
  for (int k = 0; k < 5; ++k) {
    LocalBaKeyframe kf;
    kf.slot = k;
    kf.sequence = k;
    kf.fixed = k < 2;  // K_F: the two oldest
    kf.T_w_c = kf.fixed ? truth[static_cast<std::size_t>(k)]
                        : truth[static_cast<std::size_t>(k)] * pose(0.03, -0.02, 0.04, 0.003, -0.002, 0.004);
    problem.keyframes.push_back(kf);
  }
  // Observations from the true geometry (the noisy points above are the initial guess).
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector3d& p = points[static_cast<std::size_t>(i)];
    for (int k = 0; k < 5; ++k) {
      const Eigen::Vector3d uvr = K.project(truth[static_cast<std::size_t>(k)].inverse() * p);
      KeyframeObservation o;
      o.point = i;
      o.u = uvr.x();
      o.v = uvr.y();
      o.u_right = uvr.z();
      problem.keyframes[static_cast<std::size_t>(k)].observations.push_back(o);
    }
  }
  const LocalBaResult result = solve_local_ba(problem, config);
  ASSERT_TRUE(result.usable);
  EXPECT_EQ(result.observations, 300);
  EXPECT_GT(result.initial_rms, 5.0);
  EXPECT_LT(result.final_rms, 0.05 * result.initial_rms);
  for (int k = 0; k < 2; ++k)  // K_F untouched, bit for bit
    EXPECT_TRUE(result.keyframes[static_cast<std::size_t>(k)].T_w_c.isApprox(
        problem.keyframes[static_cast<std::size_t>(k)].T_w_c, 0.0));
  for (int k = 2; k < 5; ++k) {
    EXPECT_LT(translation_error(result.keyframes[static_cast<std::size_t>(k)].T_w_c, truth[static_cast<std::size_t>(k)]), 5e-3);
  }
}

// The hand-differentiated reprojection cost of the tracking (stereo_reprojection_cost.hpp)
// against the automatically differentiated StereoReprojectionResidual.
struct CostCase {
  std::vector<PoseObservation> obs;
  double pose[7];
};

// Points in front of the camera at pose[], observed with errors of a few pixels, every fourth one
// left-only, at two level scales.
CostCase make_cost_case(const StereoIntrinsics& K, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  CostCase c;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()));
  const Eigen::Vector3d t(-120.0, 14.0, 2.5);
  c.pose[0] = q.x(); c.pose[1] = q.y(); c.pose[2] = q.z(); c.pose[3] = q.w();
  c.pose[4] = t.x(); c.pose[5] = t.y(); c.pose[6] = t.z();
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d p_c(8.0 * u(rng), 4.0 * u(rng), 20.0 + 15.0 * u(rng));
    const Eigen::Vector3d uvr = K.project(p_c);
    PoseObservation o;
    o.point_w = q * p_c + t;
    o.u = uvr.x() + 3.0 * u(rng);
    o.v = uvr.y() + 3.0 * u(rng);
    o.u_right = i % 4 == 3 ? -1.0 : uvr.z() + 3.0 * u(rng);
    o.sigma_px = i % 3 == 0 ? 1.2 : 1.0;
    c.obs.push_back(o);
  }
  return c;
}

// Residuals and ambient (7-column) Jacobian of one cost at the pose.
void evaluate_cost(const ceres::CostFunction& cost, const double* pose, std::vector<double>& r, std::vector<double>& J) {
  r.assign(static_cast<std::size_t>(cost.num_residuals()), 0.0);
  J.assign(r.size() * 7, 0.0);
  const double* params[1] = {pose};
  double* jac[1] = {J.data()};
  ASSERT_TRUE(cost.Evaluate(params, r.data(), jac));
}

TEST(StereoReprojectionCost, ResidualsAndJacobiansEqualTheAutomaticOnes) {
  const StereoIntrinsics K = deck_camera();
  for (const unsigned seed : {1u, 2u, 3u}) {
    const CostCase c = make_cost_case(K, seed);
    for (std::size_t i = 0; i < c.obs.size(); ++i) {
      const PoseObservation& o = c.obs[i];
      const Eigen::Vector3d xo(o.u, o.v, o.u_right);
      std::unique_ptr<ceres::CostFunction> cost, reference;
      if (o.u_right >= 0) {
        using F = StereoReprojectionResidual<3>::FixedPoint;
        cost = std::make_unique<StereoReprojectionCost<3>>(K, o);
        reference = std::make_unique<ceres::AutoDiffCostFunction<F, 3, 7>>(
            new F{StereoReprojectionResidual<3>(K, xo, o.sigma_px), o.point_w});
      } else {
        using F = StereoReprojectionResidual<2>::FixedPoint;
        cost = std::make_unique<StereoReprojectionCost<2>>(K, o);
        reference = std::make_unique<ceres::AutoDiffCostFunction<F, 2, 7>>(
            new F{StereoReprojectionResidual<2>(K, xo, o.sigma_px), o.point_w});
      }
      std::vector<double> r, J, r_ref, J_ref;
      evaluate_cost(*cost, c.pose, r, J);
      evaluate_cost(*reference, c.pose, r_ref, J_ref);
      ASSERT_EQ(r.size(), r_ref.size());
      for (std::size_t k = 0; k < r.size(); ++k) {
        EXPECT_NEAR(r[k], r_ref[k], 1e-9) << "observation " << i << " row " << k;
        for (std::size_t p = 0; p < 7; ++p)
          EXPECT_NEAR(J[k * 7 + p], J_ref[k * 7 + p], 1e-6 * (1.0 + std::abs(J_ref[k * 7 + p])))
              << "observation " << i << " row " << k << " parameter " << p;
      }
    }
  }
}

}  // namespace
}  // namespace deckloc::est::vo
