// The hand-written Jacobians of the point-to-plane and point-to-line costs (eqs. 14, 15) against
// Ceres' automatic derivatives of the reference functors, at random poses and points.
#include <gtest/gtest.h>

#include <random>

#include <ceres/autodiff_cost_function.h>

#include "estimation/lidar_odometry/residuals.hpp"

namespace deckloc::est::lo {
namespace {

constexpr int kTrials = 200;
constexpr double kTolerance = 1e-9;  // both evaluate the same closed form in double precision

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
    const PointToPlaneAnalyticCost analytic(src, point, normal);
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
    const PointToLineAnalyticCost analytic(src, a, b, weight);
    const ceres::AutoDiffCostFunction<PointToLineCost, 3, 7> automatic(new PointToLineCost(src, a, b, weight));
    expect_same<3>(analytic, automatic, pose.pose);
  }
}

// The residuals themselves are the distances of eqs. 14 and 15 at the identity pose.
TEST(LidarResiduals, AnalyticResidualsAreTheDistances) {
  const double identity[7] = {0, 0, 0, 1, 0, 0, 0};
  const double* params[] = {identity};
  const PointToPlaneAnalyticCost plane({1, 2, 3.5}, {0, 0, 3}, {0, 0, 1});
  double r[3];
  ASSERT_TRUE(plane.Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[0], 0.5, 1e-12);
  const PointToLineAnalyticCost line({2, 0, 0}, {0, 0, 0}, {0, 0, 1}, 1.0);  // the z axis, 2 m away
  ASSERT_TRUE(line.Evaluate(params, r, nullptr));
  EXPECT_NEAR(Eigen::Vector3d(r[0], r[1], r[2]).norm(), 2.0, 1e-12);
}

}  // namespace
}  // namespace deckloc::est::lo
