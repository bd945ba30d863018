// The batched, pre-robustified residual block the registration solves with (eqs. 14-16): its
// hand-written Jacobians against Ceres' automatic derivatives of the reference functors at random
// poses and points, its cost against the sum of Huber losses, and its Jacobian beyond the Huber
// threshold against central differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <ceres/loss_function.h>

#include "estimation/lidar_odometry/residuals.hpp"
#include "estimation/lidar_odometry/robust_correspondence_cost.hpp"

namespace deckloc::est::lo {
namespace {

constexpr int kTrials = 200;
constexpr double kTolerance = 1e-9;  // both evaluate the same closed form in double precision
constexpr double kNoRobustLoss = 1e9;  // a Huber scale no residual reaches: plain least squares

struct RandomPose {
  double pose[7];
};

RandomPose random_pose(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return {{q.x(), q.y(), q.z(), q.w(), 10 * n(rng), 10 * n(rng), n(rng)}};
}

Eigen::Vector3d random_point(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return {n(rng), n(rng), n(rng)};
}

// Residuals and Jacobians of `analytic` and `automatic` at `pose` must agree.
template <int kResiduals>
void expect_same(const ceres::CostFunction& analytic, const ceres::CostFunction& automatic, const double* pose) {
  const double* params[] = {pose};
  double r_a[kResiduals], r_b[kResiduals], J_a[kResiduals * 7], J_b[kResiduals * 7];
  double* jac_a[] = {J_a};
  double* jac_b[] = {J_b};
  ASSERT_TRUE(analytic.Evaluate(params, r_a, jac_a));
  ASSERT_TRUE(automatic.Evaluate(params, r_b, jac_b));
  for (int i = 0; i < kResiduals; ++i) EXPECT_NEAR(r_a[i], r_b[i], kTolerance);
  for (int i = 0; i < kResiduals * 7; ++i) EXPECT_NEAR(J_a[i], J_b[i], kTolerance) << "entry " << i;
}

TEST(LidarResiduals, PlaneJacobianMatchesAutomaticDerivatives) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < kTrials; ++trial) {
    const RandomPose pose = random_pose(rng);
    const Eigen::Vector3d src = random_point(rng, 30.0), point = random_point(rng, 30.0);
    const Eigen::Vector3d normal = random_point(rng, 1.0).normalized();
    Correspondences c;
    c.planes.push_back({src, point, normal});
    const RobustCorrespondenceCost analytic(c, 1.0, kNoRobustLoss);
    const ceres::AutoDiffCostFunction<PointToPlaneCost, 1, 7> automatic(new PointToPlaneCost(src, point, normal));
    expect_same<1>(analytic, automatic, pose.pose);
  }
}

TEST(LidarResiduals, LineJacobianMatchesAutomaticDerivatives) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < kTrials; ++trial) {
    const RandomPose pose = random_pose(rng);
    const Eigen::Vector3d src = random_point(rng, 30.0), a = random_point(rng, 30.0);
    const Eigen::Vector3d b = a + random_point(rng, 1.0);
    const double weight = 0.5 + trial % 3;
    Correspondences c;
    c.lines.push_back({src, a, b});
    const RobustCorrespondenceCost analytic(c, weight, kNoRobustLoss);
    const ceres::AutoDiffCostFunction<PointToLineCost, 3, 7> automatic(new PointToLineCost(src, a, b, weight));
    expect_same<3>(analytic, automatic, pose.pose);
  }
}

// The residuals themselves are the distances of eqs. 14 and 15 at the identity pose.
TEST(LidarResiduals, ResidualsAreTheDistances) {
  const double identity[7] = {0, 0, 0, 1, 0, 0, 0};
  const double* params[] = {identity};
  Correspondences c;
  c.planes.push_back({{1, 2, 3.5}, {0, 0, 3}, {0, 0, 1}});
  c.lines.push_back({{2, 0, 0}, {0, 0, 0}, {0, 0, 1}});  // the z axis, 2 m away
  const RobustCorrespondenceCost cost(c, 1.0, kNoRobustLoss);
  double r[4];
  ASSERT_TRUE(cost.Evaluate(params, r, nullptr));
  EXPECT_NEAR(Eigen::Vector3d(r[0], r[1], r[2]).norm(), 2.0, 1e-12);  // lines come first
  EXPECT_NEAR(r[3], 0.5, 1e-12);
}

// The batched, pre-robustified block: its squared residuals sum to sum rho(|r_i|^2) (eq. 16's
// cost) and its Jacobian matches central differences, inside and beyond the Huber threshold.
TEST(LidarResiduals, BatchedRobustCostIsTheHuberSumWithConsistentJacobian) {
  constexpr double kHuber = 0.05;
  std::mt19937 rng(3);
  Correspondences c;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d src = random_point(rng, 20.0);
    // Residuals from 1 cm to 0.5 m: both sides of the 5 cm Huber threshold.
    const double offset = 0.01 * (1 + i * 2.5);
    c.planes.push_back({src, src + Eigen::Vector3d(0, 0, offset), Eigen::Vector3d(0, 0, 1)});
    const Eigen::Vector3d a = src + Eigen::Vector3d(offset, 0, 0);
    c.lines.push_back({src, a, a + Eigen::Vector3d(0, 0, 1)});
  }
  const RobustCorrespondenceCost cost(c, 1.0, kHuber);
  ASSERT_EQ(cost.num_residuals(), 80);
  const double identity[7] = {0, 0, 0, 1, 0, 0, 0};
  const double* params[] = {identity};
  std::vector<double> r(80);
  ASSERT_TRUE(cost.Evaluate(params, r.data(), nullptr));
  double sum_sq = 0, expected = 0;
  for (double v : r) sum_sq += v * v;
  const ceres::HuberLoss huber(kHuber);
  for (int i = 0; i < 20; ++i) {
    const double offset = 0.01 * (1 + i * 2.5);
    double rho[3];
    huber.Evaluate(offset * offset, rho);
    expected += 2 * rho[0];  // the plane and the line residual have the same length
  }
  EXPECT_NEAR(sum_sq, expected, 1e-12);

  RandomPose pose = random_pose(rng);
  pose.pose[4] = pose.pose[5] = pose.pose[6] = 0.01;  // near the correspondences
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity().slerp(0.001, Eigen::Quaterniond(pose.pose[3], pose.pose[0], pose.pose[1], pose.pose[2]));
  pose.pose[0] = q.x(), pose.pose[1] = q.y(), pose.pose[2] = q.z(), pose.pose[3] = q.w();
  std::vector<double> J(80 * 7), r0(80), rp(80), rm(80);
  double* jac[] = {J.data()};
  const double* at[] = {pose.pose};
  ASSERT_TRUE(cost.Evaluate(at, r0.data(), jac));
  constexpr double kStep = 1e-7;
  for (int k = 0; k < 7; ++k) {
    double plus[7], minus[7];
    std::copy(pose.pose, pose.pose + 7, plus);
    std::copy(pose.pose, pose.pose + 7, minus);
    plus[k] += kStep;
    minus[k] -= kStep;
    const double* pp[] = {plus};
    const double* pm[] = {minus};
    ASSERT_TRUE(cost.Evaluate(pp, rp.data(), nullptr));
    ASSERT_TRUE(cost.Evaluate(pm, rm.data(), nullptr));
    for (int i = 0; i < 80; ++i) {
      EXPECT_NEAR(J[static_cast<std::size_t>(i * 7 + k)], (rp[i] - rm[i]) / (2 * kStep), 1e-5) << "residual " << i << " parameter " << k;
    }
  }
}

}  // namespace
}  // namespace deckloc::est::lo
