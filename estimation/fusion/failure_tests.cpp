#include "estimation/fusion/failure_tests.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace deckloc::est::fusion {
namespace {

double yaw_of(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return std::atan2(R(1, 0), R(0, 0));
}

}  // namespace

double motion_model_probability(const Eigen::Isometry3d& measured, const Eigen::Isometry3d& predicted,
                                const MotionModelTestConfig& c) {
  const Eigen::Vector3d dt = measured.translation() - predicted.translation();
  const double dyaw = std::remainder(yaw_of(measured) - yaw_of(predicted), 2.0 * M_PI);
  const double exponent = (dt.x() * dt.x() + dt.y() * dt.y()) / (2.0 * c.sigma_xy_m * c.sigma_xy_m) +
                          dyaw * dyaw / (2.0 * c.sigma_yaw_rad * c.sigma_yaw_rad);
  return std::exp(-exponent);
}

double chi_square_quantile(int dof, double z) {
  const double k = static_cast<double>(dof);
  const double a = 2.0 / (9.0 * k);
  const double base = 1.0 - a + z * std::sqrt(a);
  return k * base * base * base;
}

Disagreement disagreement_of(const Eigen::Isometry3d& A, const Matrix6d& cov_a, const Eigen::Isometry3d& B,
                             const Matrix6d& cov_b, double unobserved_variance) {
  const Vector6d d = log_of(A.inverse() * B);
  const Matrix6d S = 0.5 * (cov_a + cov_b + (cov_a + cov_b).transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(S);
  Disagreement result;
  result.dof = 0;
  const Vector6d projected = eig.eigenvectors().transpose() * d;
  for (int i = 0; i < 6; ++i) {
    const double variance = eig.eigenvalues()(i);
    if (variance <= 0 || variance >= unobserved_variance) continue;
    result.chi2 += projected(i) * projected(i) / variance;
    ++result.dof;
  }
  return result;
}

bool first_likelier_in_error(const Eigen::Isometry3d& A, const Matrix6d& cov_a, const Eigen::Isometry3d& B,
                             const Matrix6d& cov_b) {
  const Vector6d diff = log_of(A.inverse() * B);
  return diff.dot(cov_a.ldlt().solve(diff)) < diff.dot(cov_b.ldlt().solve(diff));
}

bool SensorGate::update(bool passed) {
  if (!passed) {
    admitted_ = false;
    passes_ = 0;
    return false;
  }
  if (!admitted_ && ++passes_ >= readmit_intervals_) {
    admitted_ = true;
    passes_ = 0;
  }
  return admitted_;
}

}  // namespace deckloc::est::fusion
