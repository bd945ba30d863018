#include "estimation/calibration/hand_eye_observability.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Eigenvalues>

namespace deckloc::est::calib {
namespace {

// Eigen-decomposition of a 3x3 information block into directions, best observed first.
std::array<ObservedDirection, 3> directions(const Eigen::Matrix3d& info, const Eigen::Matrix3d& R_lidar_camera,
                                            double weak_std) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (info + info.transpose()));
  std::array<ObservedDirection, 3> out;
  for (int k = 0; k < 3; ++k) {
    const int i = 2 - k;  // eigenvalues ascend
    ObservedDirection& d = out[static_cast<std::size_t>(k)];
    d.axis_camera = es.eigenvectors().col(i).normalized();
    d.axis_lidar = R_lidar_camera * d.axis_camera;
    d.singular_value = std::sqrt(std::max(0.0, es.eigenvalues()(i)));
    d.std_dev = d.singular_value > 0.0 ? 1.0 / d.singular_value : std::numeric_limits<double>::infinity();
    d.weak = d.std_dev > weak_std;
  }
  return out;
}

}  // namespace

bool HandEyeObservability::any_weak() const {
  for (const auto* set : {&rotation, &translation}) {
    for (const ObservedDirection& d : *set) {
      if (d.weak) return true;
    }
  }
  return false;
}

std::string lidar_axis_name(const Eigen::Vector3d& axis_lidar) {
  int i = 0;
  axis_lidar.cwiseAbs().maxCoeff(&i);
  static const char* names[3] = {"lidar x (forward)", "lidar y (left)", "lidar z (up)"};
  return names[i];
}

std::string HandEyeObservability::describe() const {
  std::string s;
  char buf[200];
  auto add = [&](const char* what, const ObservedDirection& d, double scale, const char* unit) {
    std::snprintf(buf, sizeof buf, "%s%s weak along %s [%.2f %.2f %.2f]: std %.3g %s", s.empty() ? "" : "; ", what,
                  lidar_axis_name(d.axis_lidar).c_str(), d.axis_lidar.x(), d.axis_lidar.y(), d.axis_lidar.z(),
                  d.std_dev * scale, unit);
    s += buf;
  };
  for (const ObservedDirection& d : rotation) {
    if (d.weak) add("rotation", d, 180.0 / M_PI, "deg");
  }
  for (const ObservedDirection& d : translation) {
    if (d.weak) add("translation", d, 100.0, "cm");
  }
  return s.empty() ? "all observed" : s;
}

Matrix6 hand_eye_information(const std::vector<MotionPair>& pairs, const Isometry3& X,
                             const std::vector<double>& weights, const HandEyeConfig& config) {
  Matrix6 H = Matrix6::Zero();
  const Eigen::Matrix3d R_X = X.linear();
  const double wr = 1.0 / (config.rotation_sigma_rad * config.rotation_sigma_rad);
  const double wt = 1.0 / (config.translation_sigma_m * config.translation_sigma_m);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    const MotionPair& p = pairs[i];
    const Eigen::AngleAxisd beta(p.B_lidar.linear());
    // Rotation rows: only dw.
    const Eigen::Matrix3d J_rw = -skew(R_X * (beta.angle() * beta.axis()));
    H.topLeftCorner<3, 3>() += w * wr * J_rw.transpose() * J_rw;
    // Translation rows: [ [R_X t_B]x , R_A - I ].
    Eigen::Matrix<double, 3, 6> J_t;
    J_t.leftCols<3>() = skew(R_X * p.B_lidar.translation());
    J_t.rightCols<3>() = p.A_camera.linear() - Eigen::Matrix3d::Identity();
    H += w * wt * J_t.transpose() * J_t;
  }
  // Reorder from [dw, dt] to the [dt, dw] of perturbed_extrinsic().
  Matrix6 P = Matrix6::Zero();
  P.topRightCorner<3, 3>().setIdentity();
  P.bottomLeftCorner<3, 3>().setIdentity();
  return P * H * P.transpose();
}

HandEyeObservability hand_eye_observability(const Matrix6& information, const Isometry3& X,
                                            const HandEyeConfig& config) {
  // Marginal information of each block (the Schur complement of the other block), so a rotation
  // that is only observed together with a translation is not counted as observed twice. A
  // pseudo-inverse keeps an unobserved block from poisoning the other.
  const Eigen::Matrix3d H_tt = information.topLeftCorner<3, 3>();
  const Eigen::Matrix3d H_ww = information.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d H_tw = information.topRightCorner<3, 3>();
  auto pinv = [](const Eigen::Matrix3d& M) {
    return Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix3d>(M).pseudoInverse();
  };
  const Eigen::Matrix3d t_marginal = H_tt - H_tw * pinv(H_ww) * H_tw.transpose();
  const Eigen::Matrix3d w_marginal = H_ww - H_tw.transpose() * pinv(H_tt) * H_tw;
  const Eigen::Matrix3d R_lidar_camera = X.linear().transpose();
  HandEyeObservability o;
  o.translation = directions(t_marginal, R_lidar_camera, config.weak_translation_std_m);
  o.rotation = directions(w_marginal, R_lidar_camera, config.weak_rotation_std_rad);
  return o;
}

}  // namespace deckloc::est::calib
