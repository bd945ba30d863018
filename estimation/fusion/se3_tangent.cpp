#include "estimation/fusion/se3_tangent.hpp"

#include <Eigen/Cholesky>

namespace deckloc::est::fusion {
Vector6d log_of(const Eigen::Isometry3d& T) {
  const Eigen::AngleAxisd aa(T.linear());
  Vector6d xi;
  xi.head<3>() = T.translation();
  xi.tail<3>() = aa.angle() * aa.axis();
  return xi;
}

Eigen::Isometry3d exp_of(const Vector6d& xi) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = xi.tail<3>();
  const double angle = w.norm();
  if (angle > 0) T.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  T.translation() = xi.head<3>();
  return T;
}

Matrix6d adjoint_of(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  Matrix6d Ad = Matrix6d::Zero();
  Ad.topLeftCorner<3, 3>() = R;
  Ad.topRightCorner<3, 3>() = skew(X.translation()) * R;
  Ad.bottomRightCorner<3, 3>() = R;
  return Ad;
}

Eigen::Isometry3d to_body_frame(const Eigen::Isometry3d& T_body_sensor, const Eigen::Isometry3d& A) {
  return T_body_sensor * A * T_body_sensor.inverse();
}

Matrix6d covariance_to_body_frame(const Eigen::Isometry3d& T_body_sensor, const Matrix6d& cov) {
  const Matrix6d Ad = adjoint_of(T_body_sensor);
  return Ad * cov * Ad.transpose();
}

Vector6d direction_to_body_frame(const Eigen::Isometry3d& T_body_sensor, const Vector6d& d) {
  return adjoint_of(T_body_sensor) * d;
}

Matrix6d compose_covariance(const Matrix6d& cov_a, const Eigen::Isometry3d& B, const Matrix6d& cov_b) {
  const Matrix6d Ad = adjoint_of(B.inverse());
  return Ad * cov_a * Ad.transpose() + cov_b;
}

Eigen::Isometry3d fraction_of(const Eigen::Isometry3d& T, double s) {
  const Eigen::AngleAxisd aa(T.linear());
  Eigen::Isometry3d F = Eigen::Isometry3d::Identity();
  F.linear() = Eigen::AngleAxisd(s * aa.angle(), aa.axis()).toRotationMatrix();
  F.translation() = s * T.translation();
  return F;
}

Matrix6d sqrt_information_of(const Matrix6d& cov, double floor_variance) {
  Matrix6d sym = 0.5 * (cov + cov.transpose());
  Eigen::LLT<Matrix6d> llt(sym);
  if (llt.info() != Eigen::Success) {
    sym.diagonal().array() += floor_variance;
    llt.compute(sym);
  }
  // Σ = L Lᵀ  =>  Σ⁻¹ = L⁻ᵀ L⁻¹, so the square-root information is L⁻¹.
  const Matrix6d L = llt.matrixL();
  return L.triangularView<Eigen::Lower>().solve(Matrix6d::Identity());
}

}  // namespace deckloc::est::fusion
