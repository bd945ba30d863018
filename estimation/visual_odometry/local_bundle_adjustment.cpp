#include "estimation/visual_odometry/local_bundle_adjustment.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <ceres/ceres.h>

#include "estimation/visual_odometry/reprojection_residual.hpp"
#include "estimation/visual_odometry/se3_manifold.hpp"

namespace deckloc::est::vo {

LocalBaProblem make_local_ba_problem(const LocalMap& map, const StereoIntrinsics& K, const LocalBaConfig& config) {
  LocalBaProblem problem;
  problem.K = K;
  const std::vector<int> window = map.keyframes_oldest_first();
  const std::size_t n_local = std::min(window.size(), static_cast<std::size_t>(std::max(1, config.local_keyframes)));
  const std::size_t first_local = window.size() - n_local;
  // P_L: every valid point a local keyframe observes.
  std::unordered_map<int, int> index_of;
  for (std::size_t w = first_local; w < window.size(); ++w) {
    for (const KeyframeObservation& o : map.keyframe(window[w]).observations) {
      if (!map.valid(o.point, o.generation) || index_of.count(o.point)) continue;
      index_of.emplace(o.point, static_cast<int>(problem.points.size()));
      problem.points.push_back({o.point, o.generation, map.point(o.point).p_w});
    }
  }
  // K_L and the K_F that see P_L.
  for (std::size_t w = 0; w < window.size(); ++w) {
    const Keyframe& kf = map.keyframe(window[w]);
    LocalBaKeyframe k;
    k.slot = window[w];
    k.sequence = kf.sequence;
    k.fixed = w < first_local;
    k.T_w_c = kf.T_w_c;
    for (const KeyframeObservation& o : kf.observations)
      if (map.valid(o.point, o.generation) && index_of.count(o.point)) k.observations.push_back(o);
    if (!k.observations.empty()) problem.keyframes.push_back(std::move(k));
  }
  return problem;
}

LocalBaResult solve_local_ba(const LocalBaProblem& in, const LocalBaConfig& config) {
  LocalBaResult out;
  out.snapshot = in.snapshot;
  out.keyframes = in.keyframes;
  out.points = in.points;
  out.point_inlier.assign(in.points.size(), 1);
  if (in.keyframes.size() < 2 || in.points.empty()) return out;
  for (LocalBaKeyframe& k : out.keyframes) k.observations.clear();

  std::unordered_map<int, std::size_t> point_index;
  for (std::size_t i = 0; i < in.points.size(); ++i) point_index.emplace(in.points[i].slot, i);
  std::vector<double> poses(7 * in.keyframes.size());
  std::vector<double> points(3 * in.points.size());
  for (std::size_t k = 0; k < in.keyframes.size(); ++k) pose_to_params(in.keyframes[k].T_w_c, &poses[7 * k]);
  for (std::size_t i = 0; i < in.points.size(); ++i)
    Eigen::Map<Eigen::Vector3d>{&points[3 * i]} = in.points[i].p_w;

  ceres::Problem problem;
  bool any_fixed = false;
  for (const LocalBaKeyframe& k : in.keyframes) any_fixed |= k.fixed;
  struct Residual { ceres::ResidualBlockId id; std::size_t point; int rows; };
  std::vector<Residual> residuals;
  for (std::size_t k = 0; k < in.keyframes.size(); ++k) {
    double* pose = &poses[7 * k];
    problem.AddParameterBlock(pose, 7, new Se3Manifold);
    // K_F fixed (eq. 12); with no K_F in the window the oldest keyframe fixes the gauge.
    if (in.keyframes[k].fixed || (!any_fixed && k == 0)) problem.SetParameterBlockConstant(pose);
    for (const KeyframeObservation& o : in.keyframes[k].observations) {
      const std::size_t i = point_index.at(o.point);
      const Eigen::Vector3d xo(o.u, o.v, o.u_right);
      ceres::ResidualBlockId id;
      int rows;
      if (o.u_right >= 0.0) {
        id = problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<StereoReprojectionResidual<3>, 3, 7, 3>(
                new StereoReprojectionResidual<3>(in.K, xo, o.sigma_px)),
            new ceres::HuberLoss(std::sqrt(kChi2Stereo)), pose, &points[3 * i]);
        rows = 3;
      } else {
        id = problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<StereoReprojectionResidual<2>, 2, 7, 3>(
                new StereoReprojectionResidual<2>(in.K, xo, o.sigma_px)),
            new ceres::HuberLoss(std::sqrt(kChi2Mono)), pose, &points[3 * i]);
        rows = 2;
      }
      residuals.push_back({id, i, rows});
    }
  }
  out.observations = static_cast<int>(residuals.size());

  auto rms = [&]() {
    ceres::Problem::EvaluateOptions eval;
    eval.apply_loss_function = false;
    double cost = 0.0;
    problem.Evaluate(eval, &cost, nullptr, nullptr, nullptr);
    int rows = 0;
    for (const Residual& r : residuals) rows += r.rows;
    return rows > 0 ? std::sqrt(2.0 * cost / rows) : 0.0;
  };
  out.initial_rms = rms();

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_SCHUR;
  options.max_num_iterations = config.max_iterations;
  options.num_threads = std::max(1, config.threads);
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  out.usable = summary.IsSolutionUsable();
  out.final_rms = rms();

  // Chi-square test of every observation at the solution.
  for (const Residual& r : residuals) {
    double res[3] = {0, 0, 0};
    problem.EvaluateResidualBlock(r.id, false, nullptr, res, nullptr);
    const double chi2 = res[0] * res[0] + res[1] * res[1] + res[2] * res[2];
    if (chi2 > (r.rows == 3 ? kChi2Stereo : kChi2Mono)) {
      ++out.outlier_observations;
      out.point_inlier[r.point] = 0;
    }
  }
  for (std::size_t k = 0; k < out.keyframes.size(); ++k) out.keyframes[k].T_w_c = params_to_pose(&poses[7 * k]);
  for (std::size_t i = 0; i < out.points.size(); ++i) out.points[i].p_w = Eigen::Map<Eigen::Vector3d>(&points[3 * i]);
  return out;
}

}  // namespace deckloc::est::vo
