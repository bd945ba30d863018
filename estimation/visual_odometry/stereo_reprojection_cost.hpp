#pragma once
// The stereo reprojection residual of eq. 11 (reprojection_residual.hpp) of one tracking
// observation, with hand-written Jacobians: kRows = 3 for a stereo observation (u, v, u_r), 2 for
// a left-only one. The pose block is [qx qy qz qw tx ty tz] of T_w_c (se3_manifold.hpp) and the
// point a constant. The pose optimisation adds one per observation with Ceres' HuberLoss (eq. 10).
//
// Why by hand: at 1080p the tracking solves 4 rounds over ~270-500 observations per frame, and
// evaluating the automatically differentiated residual (dual numbers of 7 components) was a large
// part of the optimisation's time. Tested against the automatic Jacobians.
#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "estimation/visual_odometry/pose_optimizer.hpp"
#include "estimation/visual_odometry/stereo_camera.hpp"

namespace deckloc::est::vo {

template <int kRows>
class StereoReprojectionCost final : public ceres::SizedCostFunction<kRows, 7> {
 public:
  static_assert(kRows == 2 || kRows == 3, "left (u, v) or stereo (u, v, u_r)");
  StereoReprojectionCost(const StereoIntrinsics& K, const PoseObservation& observation)
      : K_(K), o_(observation) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  StereoIntrinsics K_;
  PoseObservation o_;
};

extern template class StereoReprojectionCost<2>;
extern template class StereoReprojectionCost<3>;

}  // namespace deckloc::est::vo
