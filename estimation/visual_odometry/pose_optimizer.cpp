#include "estimation/visual_odometry/pose_optimizer.hpp"

#include <cmath>
#include <memory>

#include <ceres/ceres.h>

#include "estimation/visual_odometry/reprojection_residual.hpp"
#include "estimation/visual_odometry/se3_manifold.hpp"
#include "estimation/visual_odometry/stereo_reprojection_cost.hpp"

namespace deckloc::est::vo {
namespace {

using StereoFixed = StereoReprojectionResidual<3>::FixedPoint;
using MonoFixed = StereoReprojectionResidual<2>::FixedPoint;

// Squared whitened residual of one observation at pose `params`.
double chi2_of(const StereoIntrinsics& K, const PoseObservation& o, const double* params, int& rows) {
  double r[3] = {0, 0, 0};
  const Eigen::Vector3d obs(o.u, o.v, o.u_right);
  if (o.u_right >= 0.0) {
    rows = 3;
    StereoFixed{StereoReprojectionResidual<3>(K, obs, o.sigma_px), o.point_w}(params, r);
  } else {
    rows = 2;
    MonoFixed{StereoReprojectionResidual<2>(K, obs, o.sigma_px), o.point_w}(params, r);
  }
  return r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
}

bool in_front(const Eigen::Isometry3d& T_w_c, const Eigen::Vector3d& p_w) {
  return (T_w_c.inverse() * p_w).z() > 1e-3;
}

}  // namespace

PoseEstimate optimize_pose(const StereoIntrinsics& K, const std::vector<PoseObservation>& obs,
                           const Eigen::Isometry3d& T_w_c_guess, const PoseOptimizerConfig& config) {
  PoseEstimate out;
  out.T_w_c = T_w_c_guess;
  out.inlier.assign(obs.size(), true);
  double params[7];
  pose_to_params(T_w_c_guess, params);
  for (std::size_t i = 0; i < obs.size(); ++i) out.inlier[i] = in_front(T_w_c_guess, obs[i].point_w);

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = config.iterations_per_round;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;

  // One cost per observation and one kernel per kind, made once and shared by every round's
  // problem (which does not own them).
  std::vector<std::unique_ptr<ceres::CostFunction>> costs(obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (obs[i].u_right >= 0.0) {
      costs[i] = std::make_unique<StereoReprojectionCost<3>>(K, obs[i]);
    } else {
      costs[i] = std::make_unique<StereoReprojectionCost<2>>(K, obs[i]);
    }
  }
  ceres::HuberLoss stereo_kernel(std::sqrt(kChi2Stereo)), mono_kernel(std::sqrt(kChi2Mono));
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  auto build = [&](bool robust, ceres::Problem& problem) {
    problem.AddParameterBlock(params, 7, new Se3Manifold);
    int blocks = 0;
    for (std::size_t i = 0; i < obs.size(); ++i) {
      if (!out.inlier[i]) continue;
      ceres::LossFunction* kernel = !robust ? nullptr : obs[i].u_right >= 0.0 ? &stereo_kernel : &mono_kernel;
      problem.AddResidualBlock(costs[i].get(), kernel, params);
      ++blocks;
    }
    return blocks;
  };

  for (int round = 0; round < config.rounds; ++round) {
    ceres::Problem problem(problem_options);
    if (build(round < config.robust_rounds, problem) < 3) { out.converged = false; break; }
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    out.converged = summary.IsSolutionUsable();
    // Reclassify every observation (an earlier outlier may come back once the pose is right).
    const Eigen::Isometry3d T = params_to_pose(params);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      int rows = 0;
      const double chi2 = chi2_of(K, obs[i], params, rows);
      out.inlier[i] = in_front(T, obs[i].point_w) && chi2 < (rows == 3 ? kChi2Stereo : kChi2Mono);
    }
  }
  out.T_w_c = params_to_pose(params);

  // Statistics and covariance over the final inliers, without the robust kernel.
  double sum_sq = 0.0;
  int rows_total = 0;
  out.inliers = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!out.inlier[i]) continue;
    int rows = 0;
    sum_sq += chi2_of(K, obs[i], params, rows);
    rows_total += rows;
    ++out.inliers;
  }
  out.inlier_rms_px = rows_total > 0 ? std::sqrt(sum_sq / rows_total) : 0.0;
  if (out.inliers >= 3) {
    ceres::Problem problem(problem_options);
    build(false, problem);
    ceres::CRSMatrix J;
    ceres::Problem::EvaluateOptions eval;
    eval.apply_loss_function = false;
    // Jacobian columns are in the manifold's 6-dim tangent space.
    problem.Evaluate(eval, nullptr, nullptr, nullptr, &J);
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    for (int r = 0; r < J.num_rows; ++r) {
      Eigen::Matrix<double, 6, 1> row = Eigen::Matrix<double, 6, 1>::Zero();
      for (int k = J.rows[static_cast<std::size_t>(r)]; k < J.rows[static_cast<std::size_t>(r + 1)]; ++k)
        row(J.cols[static_cast<std::size_t>(k)]) = J.values[static_cast<std::size_t>(k)];
      H += row * row.transpose();
    }
    const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(H);
    if (lu.isInvertible()) out.covariance = lu.inverse();
  }
  return out;
}

}  // namespace deckloc::est::vo
