#include "estimation/lidar_odometry/registration.hpp"

#include <cmath>

#include <ceres/ceres.h>
#include <ceres/manifold.h>
#include <ceres/product_manifold.h>

#include "estimation/geometry/rigid_transform.hpp"
#include "estimation/lidar_odometry/residuals.hpp"
#include "estimation/lidar_odometry/robust_correspondence_cost.hpp"

namespace deckloc::est::lo {
namespace {

constexpr int kPoseSize = 7;  // [qx qy qz qw tx ty tz]
constexpr double kDof = 6.0;

double huber_weight(double r, double delta) { return r <= delta ? 1.0 : delta / r; }

}  // namespace

const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::kOk: return "ok";
    case SolveStatus::kTooFewCorrespondences: return "too few correspondences";
    case SolveStatus::kSolverFailed: return "solver failed";
    case SolveStatus::kLargeResidual: return "residual too large";
  }
  return "?";
}

Vector6d tangent_between(const Eigen::Isometry3d& T_guess, const Eigen::Isometry3d& T) {
  Vector6d d;
  d.head<3>() = T.translation() - T_guess.translation();
  const Eigen::AngleAxisd aa(T.linear() * T_guess.linear().transpose());
  d.tail<3>() = aa.angle() * aa.axis();
  return d;
}

Eigen::Isometry3d retract(const Eigen::Isometry3d& T_guess, const Vector6d& delta) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const double angle = delta.tail<3>().norm();
  const Eigen::Matrix3d dR =
      angle > 0 ? Eigen::AngleAxisd(angle, delta.tail<3>() / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  T.linear() = dR * T_guess.linear();
  T.translation() = T_guess.translation() + delta.head<3>();
  return T;
}

Registration::Registration(const MatchConfig& match, const DegeneracyConfig& degeneracy)
    : match_(match), degeneracy_(degeneracy) {}

bool Registration::optimise(const Correspondences& c, const MotionPrior* prior, Eigen::Isometry3d& T) const {
  const Eigen::Quaterniond q0(T.linear());
  double pose[kPoseSize] = {q0.x(), q0.y(), q0.z(), q0.w(), T.translation().x(), T.translation().y(),
                            T.translation().z()};
  ceres::Problem problem;
  problem.AddParameterBlock(pose, kPoseSize,
                            new ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>());
  problem.AddResidualBlock(new RobustCorrespondenceCost(c, match_.edge_weight, match_.huber_loss_m), nullptr, pose);
  if (prior != nullptr) {
    // Whitened in the correspondences' units: sum r^2 + sigma_r^2 d^T Lambda d is sigma_r^2 times
    // the negative log-likelihood of both. W = sigma_r L^T with Lambda = L L^T.
    const Eigen::LLT<Matrix6d> llt(prior->information);
    if (llt.info() == Eigen::Success) {
      const Matrix6d W = match_.residual_sigma_m * Matrix6d(llt.matrixU());
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PosePriorCost, 6, kPoseSize>(new PosePriorCost(
                                   Eigen::Quaterniond(prior->T.linear()), prior->T.translation(), W)),
                               nullptr, pose);
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;  // 6 unknowns: J^T J is tiny
  options.max_num_iterations = match_.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) return false;
  const Eigen::Quaterniond q(pose[3], pose[0], pose[1], pose[2]);
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose[4], pose[5], pose[6]);
  return true;
}

// H = sum w J^T J with J the residual's Jacobian in [dt; dtheta] at T (left perturbation):
// plane r = n.(R p + t - X_j):   J = [n^T, ((R p) x n)^T];
// line  r = w_e (R p + t - X_j) x u: J = w_e [-[u]x, [u]x [R p]x] (w_e: edge or paint weight).
void Registration::normal_matrix(const Correspondences& c, const Eigen::Isometry3d& T,
                                 RegistrationResult& out) const {
  Matrix6d H = Matrix6d::Zero();
  double sum_w_r2 = 0, sum_w = 0;
  for (const PlaneCorrespondence& p : c.planes) {
    const Eigen::Vector3d v = T.linear() * p.src;
    const double r = p.normal.dot(v + T.translation() - p.point);
    const double w = huber_weight(std::abs(r), match_.huber_loss_m);
    Vector6d J;
    J << p.normal, v.cross(p.normal);
    H += w * J * J.transpose();
    sum_w_r2 += w * r * r;
    sum_w += w;
  }
  for (const LineCorrespondence& l : c.lines) {
    const Eigen::Vector3d v = T.linear() * l.src;
    const Eigen::Vector3d u = (l.a - l.b).normalized();
    const double edge_weight = match_.edge_weight * l.weight;
    const Eigen::Vector3d r = edge_weight * (v + T.translation() - l.a).cross(u);
    const double w = huber_weight(r.norm(), match_.huber_loss_m);
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = -edge_weight * skew(u);
    J.rightCols<3>() = edge_weight * skew(u) * skew(v);
    H += w * J.transpose() * J;
    sum_w_r2 += w * r.squaredNorm();
    sum_w += w;
  }
  out.information = H;
  out.rms_residual_m = sum_w > 0 ? std::sqrt(sum_w_r2 / sum_w) : 0.0;
  const double n = static_cast<double>(c.size());
  const double sigma2 = std::max(degeneracy_.residual_sigma_floor_m * degeneracy_.residual_sigma_floor_m,
                                 n > kDof ? sum_w_r2 / (n - kDof) : 0.0);
  out.degeneracy = analyse_degeneracy(H, degeneracy_);
  out.covariance = covariance_from_information(H, sigma2, degeneracy_);
}

Matrix6d Registration::measurement_information(const RegistrationResult& result) const {
  return result.information / (match_.residual_sigma_m * match_.residual_sigma_m);
}

RegistrationResult Registration::solve(const Matcher& matcher, const FeatureSet& source,
                                       const Eigen::Isometry3d& T_guess, const MotionPrior* prior) {
  RegistrationResult out;
  out.T = T_guess;
  Eigen::Isometry3d T = T_guess;
  for (int outer = 0; outer < match_.outer_iterations; ++outer) {
    matcher.match(T, source, correspondences_);
    if (correspondences_.size() < match_.min_correspondences) {
      out.status = SolveStatus::kTooFewCorrespondences;
      out.lines = correspondences_.lines.size();
      out.planes = correspondences_.planes.size();
      return out;
    }
    if (!optimise(correspondences_, prior, T)) {
      out.status = SolveStatus::kSolverFailed;
      return out;
    }
  }
  matcher.match(T, source, correspondences_);  // the association at the solution
  out.lines = correspondences_.lines.size();
  out.planes = correspondences_.planes.size();
  if (correspondences_.size() < match_.min_correspondences) {
    out.status = SolveStatus::kTooFewCorrespondences;
    return out;
  }
  normal_matrix(correspondences_, T, out);
  // Solution remapping: the degenerate directions keep the guess, or with a motion prior the
  // prediction. With a prior, only when some direction is below unobserved_eigenvalue (by default
  // the degenerate threshold itself: always); above it the solve's own weighing of the scene's
  // weak pull against the prediction stands (lidar_odometry_config.hpp has what each choice
  // measured).
  const bool remap =
      prior == nullptr ? out.degeneracy.degenerate() : out.degeneracy.unobserved_directions > 0;
  const Eigen::Isometry3d& T_keep = prior != nullptr ? prior->T : T_guess;
  out.T = remap ? retract(T_keep, out.degeneracy.projection * tangent_between(T_keep, T)) : T;
  out.status = out.rms_residual_m > degeneracy_.max_rms_residual_m ? SolveStatus::kLargeResidual : SolveStatus::kOk;
  return out;
}

}  // namespace deckloc::est::lo
