#include "estimation/calibration/hand_eye_calibration.hpp"

#include <cmath>

#include <ceres/ceres.h>

#include "estimation/calibration/hand_eye_initial.hpp"

namespace deckloc::est::calib {
namespace {

// One pair's residual of eq. 1, A X = X B, whitened:
//   rotation:    R_X R_B R_X^T R_A^T = I, as 2 vec(q) of its unit quaternion (its rotation vector to
//                first order), / rotation_sigma;
//   translation: R_A t_X + t_A - (R_X t_B + t_X) = 0, / translation_sigma.
// X is a unit quaternion (Eigen's x, y, z, w order, on ceres::EigenQuaternionManifold) and t_X.
struct PairResidual {
  Eigen::Quaterniond q_A, q_B;
  Eigen::Vector3d t_A, t_B;
  double inv_rotation_sigma, inv_translation_sigma;

  template <typename T>
  bool operator()(const T* q_X_raw, const T* t_X_raw, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_X(q_X_raw);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_X(t_X_raw);
    Eigen::Quaternion<T> q_e = q_X * q_B.cast<T>() * q_X.conjugate() * q_A.cast<T>().conjugate();
    if (q_e.w() < T(0)) q_e.coeffs() = -q_e.coeffs();  // the same rotation, the short way round
    const Eigen::Matrix<T, 3, 1> r_R = T(2.0 * inv_rotation_sigma) * q_e.vec();
    const Eigen::Matrix<T, 3, 1> r_t =
        T(inv_translation_sigma) * (q_A.cast<T>() * t_X + t_A.cast<T>() - (q_X * t_B.cast<T>() + t_X));
    for (int i = 0; i < 3; ++i) {
      r[i] = r_R[i];
      r[3 + i] = r_t[i];
    }
    return true;
  }
};

// The prior: X near the caller's extrinsic, in the same whitened form.
struct PriorResidual {
  Eigen::Quaterniond q_P;
  Eigen::Vector3d t_P;
  double inv_rotation_sigma, inv_translation_sigma;

  template <typename T>
  bool operator()(const T* q_X_raw, const T* t_X_raw, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_X(q_X_raw);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_X(t_X_raw);
    Eigen::Quaternion<T> q_e = q_X * q_P.cast<T>().conjugate();
    if (q_e.w() < T(0)) q_e.coeffs() = -q_e.coeffs();
    for (int i = 0; i < 3; ++i) {
      r[i] = T(2.0 * inv_rotation_sigma) * q_e.vec()[i];
      r[3 + i] = T(inv_translation_sigma) * (t_X[i] - T(t_P[i]));
    }
    return true;
  }
};

bool finite(const Isometry3& T) { return T.matrix().allFinite(); }

PairResidual residual_of(const MotionPair& p, const HandEyeConfig& c) {
  return {Eigen::Quaterniond(p.A_camera.linear()).normalized(), Eigen::Quaterniond(p.B_lidar.linear()).normalized(),
          p.A_camera.translation(), p.B_lidar.translation(), 1.0 / c.rotation_sigma_rad, 1.0 / c.translation_sigma_m};
}

}  // namespace

double hand_eye_cost(std::vector<MotionPair>::const_iterator begin, std::vector<MotionPair>::const_iterator end,
                     const Isometry3& T_camera_lidar, const HandEyeConfig& config) {
  const Eigen::Vector4d q = Eigen::Quaterniond(T_camera_lidar.linear()).normalized().coeffs();
  const Eigen::Vector3d t = T_camera_lidar.translation();
  const double a2 = config.robust_loss_scale * config.robust_loss_scale;
  double cost = 0.0;
  for (auto p = begin; p != end; ++p) {
    double res[6];
    residual_of(*p, config)(q.data(), t.data(), res);
    cost += a2 * std::log1p(Eigen::Map<const Eigen::Matrix<double, 6, 1>>(res).squaredNorm() / a2);
  }
  return cost;
}

const char* to_string(HandEyeStatus s) {
  switch (s) {
    case HandEyeStatus::kOk: return "ok";
    case HandEyeStatus::kTooFewPairs: return "too few motion pairs";
    case HandEyeStatus::kInvalidInput: return "invalid input";
    case HandEyeStatus::kSolverFailed: return "solver failed";
  }
  return "unknown";
}

HandEyeResult calibrate_hand_eye(const std::vector<MotionPair>& pairs, const Isometry3& prior_T_camera_lidar,
                                 const HandEyeConfig& config) {
  HandEyeResult r;
  r.T_camera_lidar = prior_T_camera_lidar;
  r.initial_T_camera_lidar = prior_T_camera_lidar;
  if (static_cast<int>(pairs.size()) < config.min_pairs) {
    r.status = HandEyeStatus::kTooFewPairs;
    r.message = std::to_string(pairs.size()) + " motion pairs, " + std::to_string(config.min_pairs) + " needed";
    return r;
  }
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!finite(pairs[i].A_camera) || !finite(pairs[i].B_lidar)) {
      r.status = HandEyeStatus::kInvalidInput;
      r.message = "motion pair " + std::to_string(i) + " is not finite";
      return r;
    }
  }

  // OpenCV's linear estimate is least squares: a few bad pairs can throw it far off (tens of
  // degrees with 20 % outliers). The refinement starts from it or from the prior, whichever the
  // robust cost prefers (holding the translation: from the prior).
  if (config.hold_translation) {
    r.initial_T_camera_lidar = prior_T_camera_lidar;
  } else if (const std::optional<Isometry3> X0 = initial_hand_eye(pairs, config)) {
    r.initial_T_camera_lidar = *X0;
    r.initial_from_opencv = true;
  }
  const Isometry3 start =
      !r.initial_from_opencv || hand_eye_cost(pairs.begin(), pairs.end(), r.initial_T_camera_lidar, config) <=
                                    hand_eye_cost(pairs.begin(), pairs.end(), prior_T_camera_lidar, config)
          ? r.initial_T_camera_lidar
          : prior_T_camera_lidar;

  Eigen::Quaterniond q(start.linear());
  q.normalize();
  Eigen::Vector3d t = start.translation();
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddParameterBlock(q.coeffs().data(), 4, new ceres::EigenQuaternionManifold);
  problem.AddParameterBlock(t.data(), 3);
  if (config.hold_translation) problem.SetParameterBlockConstant(t.data());
  for (const MotionPair& p : pairs) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PairResidual, 6, 4, 3>(new PairResidual(residual_of(p, config))),
                             new ceres::CauchyLoss(config.robust_loss_scale), q.coeffs().data(), t.data());
  }
  const Eigen::Quaterniond q_prior(prior_T_camera_lidar.linear());
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 6, 4, 3>(new PriorResidual{
                               q_prior.normalized(), prior_T_camera_lidar.translation(),
                               1.0 / config.prior_rotation_sigma_rad, 1.0 / config.prior_translation_sigma_m}),
                           nullptr, q.coeffs().data(), t.data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = config.max_iterations;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  r.iterations = static_cast<int>(summary.iterations.size());
  if (!summary.IsSolutionUsable() || !q.coeffs().allFinite() || !t.allFinite()) {
    r.status = HandEyeStatus::kSolverFailed;
    r.message = summary.BriefReport();
    return r;
  }
  r.T_camera_lidar = Isometry3::Identity();
  r.T_camera_lidar.linear() = q.normalized().toRotationMatrix();
  r.T_camera_lidar.translation() = t;

  // Robust weights rho'(s) of the Cauchy loss, rho(s) = a^2 log(1 + s / a^2), at the solution.
  const double a2 = config.robust_loss_scale * config.robust_loss_scale;
  r.pair_weights.reserve(pairs.size());
  double sum_r2 = 0.0, sum_t2 = 0.0;
  int inliers = 0;
  for (const MotionPair& p : pairs) {
    const PairResidual f = residual_of(p, config);
    const Eigen::Vector4d qc = q.normalized().coeffs();
    double res[6];
    f(qc.data(), t.data(), res);
    const Eigen::Map<const Eigen::Matrix<double, 6, 1>> e(res);
    const double w = 1.0 / (1.0 + e.squaredNorm() / a2);
    r.pair_weights.push_back(w);
    if (w < 0.1) {
      ++r.outliers;
      continue;
    }
    ++inliers;
    sum_r2 += e.head<3>().squaredNorm() * config.rotation_sigma_rad * config.rotation_sigma_rad;
    sum_t2 += e.tail<3>().squaredNorm() * config.translation_sigma_m * config.translation_sigma_m;
  }
  if (inliers > 0) {
    r.rms_rotation_residual_rad = std::sqrt(sum_r2 / inliers);
    r.rms_translation_residual_m = std::sqrt(sum_t2 / inliers);
  }

  r.information = hand_eye_information(pairs, r.T_camera_lidar, r.pair_weights, config);
  r.observability = hand_eye_observability(r.information, r.T_camera_lidar, config);
  Matrix6 prior_information = Matrix6::Zero();
  prior_information.diagonal() << Eigen::Vector3d::Constant(1.0 / (config.prior_translation_sigma_m * config.prior_translation_sigma_m)),
      Eigen::Vector3d::Constant(1.0 / (config.prior_rotation_sigma_rad * config.prior_rotation_sigma_rad));
  r.covariance = (r.information + prior_information).inverse();
  r.status = HandEyeStatus::kOk;
  return r;
}

}  // namespace deckloc::est::calib
