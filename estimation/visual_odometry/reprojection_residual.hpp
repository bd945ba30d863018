#pragma once
// The stereo reprojection residual of eqs. 10-11 for a camera pose T_w_c ([q, t], see
// se3_manifold.hpp) and a point X_w in the world frame:
//   X_c = R^T (X_w - t),  r = (x_obs - pi(X_c)) / sigma,
//   pi(X_c) = [fx X/Z + cx, fy Y/Z + cy, fx (X - b)/Z + cx]                         (eq. 11)
// sigma = the keypoint's level scale (1 px on level 0), so a residual block's squared norm is
// chi-square distributed with 3 (stereo) or 2 (left only) degrees of freedom for an inlier.
// Templated on the number of rows so the same code serves a left-only observation (the first
// two rows). The point can be a constant (tracking) or a parameter block (bundle adjustment).
#include <Eigen/Geometry>

#include "estimation/visual_odometry/stereo_camera.hpp"

namespace deckloc::est::vo {

template <int kRows>
struct StereoReprojectionResidual {
  static_assert(kRows == 2 || kRows == 3, "left (u, v) or stereo (u, v, u_r)");
  StereoReprojectionResidual(const StereoIntrinsics& K, const Eigen::Vector3d& observed, double sigma)
      : K_(K), observed_(observed), inv_sigma_(1.0 / sigma) {}

  template <typename T>
  bool operator()(const T* pose, const T* point_w, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(pose);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(pose + 4);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> X_w(point_w);
    const Eigen::Matrix<T, 3, 1> X_c = q.conjugate() * (X_w - t);
    const T iz = T(1.0) / X_c.z();
    residual[0] = (T(observed_.x()) - (T(K_.fx) * X_c.x() * iz + T(K_.cx))) * T(inv_sigma_);
    residual[1] = (T(observed_.y()) - (T(K_.fy) * X_c.y() * iz + T(K_.cy))) * T(inv_sigma_);
    if constexpr (kRows == 3)
      residual[2] = (T(observed_.z()) - (T(K_.fx) * (X_c.x() - T(K_.baseline_m)) * iz + T(K_.cx))) *
                    T(inv_sigma_);
    return true;
  }

  // A tracking residual: the point is a constant.
  struct FixedPoint {
    StereoReprojectionResidual inner;
    Eigen::Vector3d X_w;
    template <typename T>
    bool operator()(const T* pose, T* residual) const {
      const T p[3] = {T(X_w.x()), T(X_w.y()), T(X_w.z())};
      return inner(pose, p, residual);
    }
  };

 private:
  StereoIntrinsics K_;
  Eigen::Vector3d observed_;  // u, v, u_r (u_r unused when kRows == 2)
  double inv_sigma_;
};

// Chi-square 95 % quantiles (ORB-SLAM2's outlier thresholds).
inline constexpr double kChi2Stereo = 7.815;  // 3 DoF
inline constexpr double kChi2Mono = 5.991;    // 2 DoF

}  // namespace deckloc::est::vo
