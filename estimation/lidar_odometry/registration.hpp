#pragma once
// One registration of a sweep's features against a target (eq. 16):
//   {R, t} = argmin sum_{i in E_k} rho(d_e^2) + sum_{i in H_k} rho(d_H^2),
// solved with Ceres on a quaternion x R^3 product manifold from an initial guess (the
// constant-velocity prediction), re-associating a few times. Afterwards the normal matrix is
// formed at the solution, its degeneracy analysed, the covariance reported, and the update from
// the guess (the prior's pose when there is one) remapped onto the well-constrained directions.
#include <Eigen/Geometry>

#include "estimation/lidar_odometry/correspondences.hpp"
#include "estimation/lidar_odometry/degeneracy.hpp"
#include "estimation/lidar_odometry/lidar_odometry_config.hpp"

namespace deckloc::est::lo {

enum class SolveStatus { kOk, kTooFewCorrespondences, kSolverFailed, kLargeResidual };
const char* to_string(SolveStatus s);

struct RegistrationResult {
  SolveStatus status = SolveStatus::kTooFewCorrespondences;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // T_target_source (remapped)
  Matrix6d information = Matrix6d::Zero();  // J^T W J in [dt; dtheta], left perturbation in target
  Matrix6d covariance = Matrix6d::Identity();
  DegeneracyReport degeneracy;
  std::size_t lines = 0, planes = 0;
  double rms_residual_m = 0;
  bool ok() const { return status == SolveStatus::kOk; }
};

// The constant-velocity prediction of the solved pose and its information (the inverse of its
// covariance) in the solve's tangent [dt; dtheta] (left perturbation in the target frame).
struct MotionPrior {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Matrix6d information = Matrix6d::Zero();
};

class Registration {
 public:
  Registration(const MatchConfig& match, const DegeneracyConfig& degeneracy);
  // T_guess starts the solve; the prior, when given, pulls the solution toward the prediction as
  // firmly as the prediction is known. Degenerate directions keep the prior's pose (T_guess
  // without a prior); with a prior, only when one is below unobserved_eigenvalue.
  RegistrationResult solve(const Matcher& matcher, const FeatureSet& source, const Eigen::Isometry3d& T_guess,
                           const MotionPrior* prior);
  // The information the correspondences of a solve carry about its pose: result.information
  // over the residual variance, in the prior's units.
  Matrix6d measurement_information(const RegistrationResult& result) const;

 private:
  bool optimise(const Correspondences& c, const MotionPrior* prior, Eigen::Isometry3d& T) const;
  void normal_matrix(const Correspondences& c, const Eigen::Isometry3d& T, RegistrationResult& out) const;

  MatchConfig match_;
  DegeneracyConfig degeneracy_;
  Correspondences correspondences_;  // reused across solves
};

// The tangent difference [dt; dtheta] with T = (Exp(dtheta) R_guess, t_guess + dt), and back.
Vector6d tangent_between(const Eigen::Isometry3d& T_guess, const Eigen::Isometry3d& T);
Eigen::Isometry3d retract(const Eigen::Isometry3d& T_guess, const Vector6d& delta);

}  // namespace deckloc::est::lo
