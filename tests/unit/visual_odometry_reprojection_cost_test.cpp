// The hand-differentiated stereo reprojection cost of the pose optimisation against the
// automatically differentiated StereoReprojectionResidual: the same residuals and Jacobians, for
// stereo and left-only observations at a pose far from the identity.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <ceres/ceres.h>

#include "estimation/visual_odometry/reprojection_residual.hpp"
#include "estimation/visual_odometry/stereo_reprojection_cost.hpp"

namespace deckloc::est::vo {
namespace {

StereoIntrinsics deck_camera() {
  StereoIntrinsics K;
  K.fx = K.fy = 16.0e3 / 5.86;
  K.cx = 960.0;
  K.cy = 540.0;
  K.baseline_m = 0.07;
  return K;
}

struct Case {
  std::vector<PoseObservation> obs;
  double pose[7];
};

// Points in front of the camera at pose[], observed with errors of a few pixels, every fourth one
// left-only, at two level scales.
Case make_case(const StereoIntrinsics& K, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Case c;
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
void evaluate(const ceres::CostFunction& cost, const double* pose, std::vector<double>& r, std::vector<double>& J) {
  r.assign(static_cast<std::size_t>(cost.num_residuals()), 0.0);
  J.assign(r.size() * 7, 0.0);
  const double* params[1] = {pose};
  double* jac[1] = {J.data()};
  ASSERT_TRUE(cost.Evaluate(params, r.data(), jac));
}

TEST(StereoReprojectionCost, ResidualsAndJacobiansEqualTheAutomaticOnes) {
  const StereoIntrinsics K = deck_camera();
  for (const unsigned seed : {1u, 2u, 3u}) {
    const Case c = make_case(K, seed);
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
      evaluate(*cost, c.pose, r, J);
      evaluate(*reference, c.pose, r_ref, J_ref);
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
