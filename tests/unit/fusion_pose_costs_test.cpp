// The hand-differentiated pose costs (pose_costs.hpp) against the automatically differentiated
// factors they replace: the same residuals and the same Jacobians, at poses far from the identity
// and at errors far from zero.
#include <random>

#include <gtest/gtest.h>

#include <ceres/cost_function.h>

#include "estimation/fusion/pose_costs.hpp"
#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::est::fusion {
namespace {

Eigen::Isometry3d random_pose(std::mt19937& rng, double scale_m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy(3.0 * u(rng), 1.4 * u(rng), 3.0 * u(rng));
  T.translation() = scale_m * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return T;
}

Matrix6d random_sqrt_information(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix6d L = Matrix6d::Zero();
  for (int r = 0; r < 6; ++r) {
    L(r, r) = 50.0 + 50.0 * u(rng);
    for (int c = r + 1; c < 6; ++c) L(r, c) = 10.0 * u(rng);
  }
  return L;
}

// Residuals and ambient Jacobians of two cost functions over the same blocks, compared.
void expect_same(const ceres::CostFunction& analytic, const ceres::CostFunction& reference,
                 std::vector<double*> blocks) {
  const int n = static_cast<int>(blocks.size());
  std::vector<std::vector<double>> Ja(n, std::vector<double>(6 * kPoseParams)), Jr = Ja;
  std::vector<double*> pa, pr;
  for (int i = 0; i < n; ++i) {
    pa.push_back(Ja[static_cast<std::size_t>(i)].data());
    pr.push_back(Jr[static_cast<std::size_t>(i)].data());
  }
  double ra[6], rr[6];
  ASSERT_TRUE(analytic.Evaluate(blocks.data(), ra, pa.data()));
  ASSERT_TRUE(reference.Evaluate(blocks.data(), rr, pr.data()));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(ra[i], rr[i], 1e-9 * (1.0 + std::abs(rr[i])));
  // Compare in the tangent space: ambient Jacobians may differ along the quaternion's norm,
  // which the manifold never moves.
  const PoseManifold manifold;
  for (int b = 0; b < n; ++b) {
    Eigen::Matrix<double, kPoseParams, 6, Eigen::RowMajor> plus;
    manifold.PlusJacobian(blocks[static_cast<std::size_t>(b)], plus.data());
    const Eigen::Map<Eigen::Matrix<double, 6, kPoseParams, Eigen::RowMajor>> A(pa[static_cast<std::size_t>(b)]),
        R(pr[static_cast<std::size_t>(b)]);
    const Matrix6d ta = A * plus, tr = R * plus;
    EXPECT_LT((ta - tr).norm(), 1e-8 * (1.0 + tr.norm())) << "block " << b << "\n" << ta << "\n\n" << tr;
  }
}

class FusionPoseCosts : public ::testing::Test {
 protected:
  std::mt19937 rng{11};
  double a[kPoseParams], b[kPoseParams];
  void draw() {
    pose_to_params(random_pose(rng, 200.0), a);
    pose_to_params(random_pose(rng, 200.0), b);
  }
};

TEST_F(FusionPoseCosts, BetweenCostMatchesTheAutomaticallyDifferentiatedFactor) {
  for (int k = 0; k < 20; ++k) {
    draw();
    const Eigen::Isometry3d M = random_pose(rng, 5.0);
    const Matrix6d L = random_sqrt_information(rng);
    std::unique_ptr<ceres::CostFunction> reference(BetweenFactor::create(M, L));
    expect_same(BetweenCost(M, L), *reference, {a, b});
  }
}

TEST_F(FusionPoseCosts, PosePriorCostMatchesTheAutomaticallyDifferentiatedFactor) {
  for (int k = 0; k < 20; ++k) {
    draw();
    const Eigen::Isometry3d P = random_pose(rng, 200.0);
    const Matrix6d L = random_sqrt_information(rng);
    std::unique_ptr<ceres::CostFunction> reference(PriorFactor::create(P, L));
    expect_same(PosePriorCost(P, L), *reference, {a});
  }
}

}  // namespace
}  // namespace deckloc::est::fusion
