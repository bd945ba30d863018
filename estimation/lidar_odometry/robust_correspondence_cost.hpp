#pragma once
// All point-to-line (eq. 14) and point-to-plane (eq. 15) residuals of one registration as a single
// Ceres residual block, each already robustified: r~ = r sqrt(rho(|r|^2) / |r|^2) with rho the
// Huber loss, so that |r~|^2 = rho(|r|^2) and the cost is exactly eq. 16's sum of rho over the
// correspondences. Ceres then runs plain Gauss-Newton/LM on r~ instead of its own per-block loss
// correction (same objective, slightly different steps).
//
// Why one block: measured on the nominal run's sweeps, Ceres' per-residual-block bookkeeping
// (ResidualBlock::Evaluate, the program evaluator, validity checks, an allocation per block) cost
// about a quarter of the lidar odometry's time with ~700 one-line residual blocks per solve.
#include <Eigen/Core>

#include <ceres/cost_function.h>

#include "estimation/lidar_odometry/correspondences.hpp"

namespace deckloc::est::lo {

class RobustCorrespondenceCost : public ceres::CostFunction {
 public:
  // The correspondences must outlive the cost; the pose block is [qx qy qz qw tx ty tz].
  RobustCorrespondenceCost(const Correspondences& c, double edge_weight, double huber_loss_m);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  // sqrt(rho(s) / s) for the Huber loss of scale delta, and its derivative by s.
  static void huber_scale(double s, double delta, double& scale, double& dscale_ds);

 private:
  const Correspondences& c_;
  double edge_weight_, huber_loss_m_;
};

}  // namespace deckloc::est::lo
