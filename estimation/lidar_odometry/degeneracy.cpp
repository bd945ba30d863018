#include "estimation/lidar_odometry/degeneracy.hpp"

#include <Eigen/Eigenvalues>

namespace deckloc::est::lo {
namespace {

Vector6d scale_of(const DegeneracyConfig& c) {
  Vector6d s;
  s << 1, 1, 1, 1 / c.rotation_lever_m, 1 / c.rotation_lever_m, 1 / c.rotation_lever_m;
  return s;  // delta = S delta_scaled: a unit of scaled rotation is 1 m of arc at the lever
}

}  // namespace

const char* to_string(Axis a) {
  switch (a) {
    case Axis::kX: return "x";
    case Axis::kY: return "y";
    case Axis::kZ: return "z";
    case Axis::kRoll: return "roll";
    case Axis::kPitch: return "pitch";
    case Axis::kYaw: return "yaw";
  }
  return "?";
}

DegeneracyReport analyse_degeneracy(const Matrix6d& H, const DegeneracyConfig& config) {
  const Eigen::DiagonalMatrix<double, 6> S(scale_of(config));
  const Matrix6d Hs = S * H * S;  // information in the scaled coordinates
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(Hs);
  DegeneracyReport r;
  r.eigenvalues = eig.eigenvalues();
  r.weakest_direction = eig.eigenvectors().col(0);
  Eigen::Index axis = 0;
  r.weakest_direction.cwiseAbs().maxCoeff(&axis);
  r.weakest_axis = static_cast<Axis>(axis);
  Matrix6d Ps = Matrix6d::Zero();  // V^-1 V_u = sum of v v^T over the well-constrained v
  for (int i = 0; i < 6; ++i) {
    const Vector6d v = eig.eigenvectors().col(i);
    if (r.eigenvalues(i) < config.min_eigenvalue) {
      ++r.degenerate_directions;
    } else {
      Ps += v * v.transpose();
    }
    if (r.eigenvalues(i) < config.unobserved_eigenvalue) ++r.unobserved_directions;
  }
  const Eigen::DiagonalMatrix<double, 6> S_inv(scale_of(config).cwiseInverse());
  r.projection = S * Ps * S_inv;
  return r;
}

Matrix6d covariance_from_information(const Matrix6d& H, double sigma2, const DegeneracyConfig& config) {
  const Eigen::DiagonalMatrix<double, 6> S(scale_of(config));
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(S * H * S);
  Matrix6d cov_s = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) {
    const Vector6d v = eig.eigenvectors().col(i);
    const double lambda = eig.eigenvalues()(i);
    const double var = lambda < config.min_eigenvalue ? config.degenerate_variance : sigma2 / lambda;
    cov_s += var * v * v.transpose();
  }
  return S * cov_s * S;
}

}  // namespace deckloc::est::lo
