#pragma once
// SE(3) as a Ceres manifold for a pose T_w_c stored as [qx qy qz qw tx ty tz] (Eigen order),
// perturbed on the right in the body (camera) frame: T ⊞ [δθ, δt] = T * (Exp(δθ), δt), i.e.
// q' = q * Exp(δθ), t' = t + R δt. A covariance in this tangent space is therefore the
// uncertainty of the pose expressed in its own camera frame, which is also the covariance of a
// relative motion T_prev_curr = T_w_prev^-1 T_w_curr when T_w_prev is held fixed.
#include <ceres/autodiff_manifold.h>
#include <ceres/rotation.h>

#include <Eigen/Geometry>

namespace deckloc::est::vo {

struct Se3RightPlus {
  template <typename T>
  bool Plus(const T* x, const T* delta, T* x_plus) const {
    T q_delta_wxyz[4];
    ceres::AngleAxisToQuaternion(delta, q_delta_wxyz);
    const Eigen::Quaternion<T> dq(q_delta_wxyz[0], q_delta_wxyz[1], q_delta_wxyz[2], q_delta_wxyz[3]);
    const Eigen::Map<const Eigen::Quaternion<T>> q(x);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(x + 4);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> dt(delta + 3);
    Eigen::Map<Eigen::Quaternion<T>> q_out(x_plus);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> t_out(x_plus + 4);
    q_out = (q * dq).normalized();
    t_out = t + q * dt;
    return true;
  }

  template <typename T>
  bool Minus(const T* y, const T* x, T* y_minus_x) const {
    const Eigen::Map<const Eigen::Quaternion<T>> qx(x), qy(y);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> tx(x + 4), ty(y + 4);
    const Eigen::Quaternion<T> dq = qx.conjugate() * qy;
    const T dq_wxyz[4] = {dq.w(), dq.x(), dq.y(), dq.z()};
    ceres::QuaternionToAngleAxis(dq_wxyz, y_minus_x);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> dt(y_minus_x + 3);
    dt = qx.conjugate() * (ty - tx);
    return true;
  }
};

using Se3Manifold = ceres::AutoDiffManifold<Se3RightPlus, 7, 6>;

inline void pose_to_params(const Eigen::Isometry3d& T, double* params) {
  const Eigen::Quaterniond q(T.linear());
  params[0] = q.x(); params[1] = q.y(); params[2] = q.z(); params[3] = q.w();
  params[4] = T.translation().x(); params[5] = T.translation().y(); params[6] = T.translation().z();
}

inline Eigen::Isometry3d params_to_pose(const double* params) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(params[3], params[0], params[1], params[2]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(params[4], params[5], params[6]);
  return T;
}

}  // namespace deckloc::est::vo
