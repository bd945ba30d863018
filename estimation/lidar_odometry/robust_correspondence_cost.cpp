#include "estimation/lidar_odometry/robust_correspondence_cost.hpp"

#include <cmath>

#include "estimation/lidar_odometry/residuals.hpp"

namespace deckloc::est::lo {
namespace {

constexpr int kPoseSize = 7;
using PoseJacobian = Eigen::Matrix<double, 1, kPoseSize>;

}  // namespace

RobustCorrespondenceCost::RobustCorrespondenceCost(const Correspondences& c, double edge_weight, double huber_loss_m)
    : c_(c), edge_weight_(edge_weight), huber_loss_m_(huber_loss_m) {
  set_num_residuals(static_cast<int>(3 * c.lines.size() + c.planes.size()));
  mutable_parameter_block_sizes()->push_back(kPoseSize);
}

void RobustCorrespondenceCost::huber_scale(double s, double delta, double& scale, double& dscale_ds) {
  // Huber: rho(s) = s for s <= delta^2, 2 delta sqrt(s) - delta^2 beyond (ceres::HuberLoss).
  const double d2 = delta * delta;
  if (s <= d2) {
    scale = 1.0;
    dscale_ds = 0.0;
    return;
  }
  const double root = std::sqrt(s);
  scale = std::sqrt(2.0 * delta / root - d2 / s);
  // d/ds (2 delta s^-1/2 - delta^2 s^-1) = -delta s^-3/2 + delta^2 s^-2
  dscale_ds = (-delta / (s * root) + d2 / (s * s)) / (2.0 * scale);
}

bool RobustCorrespondenceCost::Evaluate(double const* const* parameters, double* residuals,
                                        double** jacobians) const {
  const double* pose = parameters[0];
  const Eigen::Vector3d t(pose[4], pose[5], pose[6]);
  double* J = jacobians != nullptr ? jacobians[0] : nullptr;  // row-major, num_residuals x 7
  int row = 0;
  Eigen::Vector3d Rp;
  for (const LineCorrespondence& l : c_.lines) {
    const Eigen::Matrix<double, 3, 4> D = rotated_point_jacobian(pose, l.src, Rp);
    const Eigen::Vector3d u = (l.a - l.b).normalized();
    Eigen::Matrix3d minus_u_skew;  // r = w (q - a) x u = -w [u]x (q - a)
    minus_u_skew << 0, u.z(), -u.y(), -u.z(), 0, u.x(), u.y(), -u.x(), 0;
    minus_u_skew *= edge_weight_ * l.weight;
    const Eigen::Vector3d r = minus_u_skew * (Rp + t - l.a);
    double scale = 1, dscale = 0;
    huber_scale(r.squaredNorm(), huber_loss_m_, scale, dscale);
    Eigen::Map<Eigen::Vector3d>(residuals + row) = scale * r;
    if (J != nullptr) {
      Eigen::Matrix<double, 3, kPoseSize> dr;
      dr.leftCols<4>() = minus_u_skew * D;
      dr.rightCols<3>() = minus_u_skew;
      // d(scale r) = (scale I + 2 dscale/ds r r^T) dr
      const Eigen::Matrix3d chain = scale * Eigen::Matrix3d::Identity() + 2.0 * dscale * r * r.transpose();
      Eigen::Map<Eigen::Matrix<double, 3, kPoseSize, Eigen::RowMajor>>(J + row * kPoseSize) = chain * dr;
    }
    row += 3;
  }
  for (const PlaneCorrespondence& p : c_.planes) {
    const Eigen::Matrix<double, 3, 4> D = rotated_point_jacobian(pose, p.src, Rp);
    const double r = p.normal.dot(Rp + t - p.point);
    double scale = 1, dscale = 0;
    huber_scale(r * r, huber_loss_m_, scale, dscale);
    residuals[row] = scale * r;
    if (J != nullptr) {
      const double chain = scale + 2.0 * dscale * r * r;
      Eigen::Map<PoseJacobian> out(J + row * kPoseSize);
      out.leftCols<4>() = chain * (p.normal.transpose() * D);
      out.rightCols<3>() = chain * p.normal.transpose();
    }
    ++row;
  }
  return true;
}

}  // namespace deckloc::est::lo
