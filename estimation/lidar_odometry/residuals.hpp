#pragma once
// Ceres cost functors of eqs. 14 and 15. The pose block is 7 numbers [qx qy qz qw tx ty tz]
// (Eigen quaternion order) mapping source points into the target: q = R p + t.
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimation/geometry/quaternion_rotation_jacobian.hpp"

namespace deckloc::est::lo {

template <typename T>
void transform_point(const T* pose, const Eigen::Vector3d& p, T* q) {
  // ceres::QuaternionRotatePoint wants [w x y z].
  const T wxyz[4] = {pose[3], pose[0], pose[1], pose[2]};
  const T pt[3] = {T(p.x()), T(p.y()), T(p.z())};
  ceres::UnitQuaternionRotatePoint(wxyz, pt, q);
  q[0] += pose[4];
  q[1] += pose[5];
  q[2] += pose[6];
}

// Eq. 14: d_e = |(X_i - X_j) x (X_i - X_l)| / |X_j - X_l|. Since (X_i - X_j) x (X_i - X_l) =
// (X_i - X_j) x (X_j - X_l), the residual is the 3-vector (X_i - X_j) x (X_j - X_l) / |X_j - X_l|,
// linear in X_i, whose norm is d_e.
struct PointToLineCost {
  PointToLineCost(const Eigen::Vector3d& src, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double weight)
      : src_(src), a_(a), dir_((a - b) / (a - b).norm()), weight_(weight) {}
  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    T q[3];
    transform_point(pose, src_, q);
    const T d[3] = {q[0] - T(a_.x()), q[1] - T(a_.y()), q[2] - T(a_.z())};
    residual[0] = T(weight_) * (d[1] * T(dir_.z()) - d[2] * T(dir_.y()));
    residual[1] = T(weight_) * (d[2] * T(dir_.x()) - d[0] * T(dir_.z()));
    residual[2] = T(weight_) * (d[0] * T(dir_.y()) - d[1] * T(dir_.x()));
    return true;
  }

 private:
  Eigen::Vector3d src_, a_, dir_;
  double weight_;
};

// Eq. 15: d_H = |(X_i - X_j) . n| with n the unit normal (X_j - X_l) x (X_j - X_m) normalised
// (the paper writes the outer product as a cross; the distance to a plane is the dot product).
struct PointToPlaneCost {
  PointToPlaneCost(const Eigen::Vector3d& src, const Eigen::Vector3d& point, const Eigen::Vector3d& normal)
      : src_(src), point_(point), normal_(normal) {}
  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    T q[3];
    transform_point(pose, src_, q);
    residual[0] = (q[0] - T(point_.x())) * T(normal_.x()) + (q[1] - T(point_.y())) * T(normal_.y()) +
                  (q[2] - T(point_.z())) * T(normal_.z());
    return true;
  }

 private:
  Eigen::Vector3d src_, point_, normal_;
};

// The motion prior: W [t - t_p; 2 vec(q q_p^-1)], the difference from the predicted pose in the
// solve's own tangent (translation, then the small rotation from the prediction to the estimate,
// both in the target frame), whitened by W (W^T W = the prediction's information, scaled to the
// correspondences' residual units).
struct PosePriorCost {
  PosePriorCost(const Eigen::Quaterniond& q_prior, const Eigen::Vector3d& t_prior, const Eigen::Matrix<double, 6, 6>& W)
      : q_inv_(q_prior.conjugate()), t_(t_prior), W_(W) {}
  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    const Eigen::Quaternion<T> q(pose[3], pose[0], pose[1], pose[2]);
    const Eigen::Quaternion<T> d = q * q_inv_.cast<T>();
    const T sign = d.w() < T(0) ? T(-1) : T(1);
    Eigen::Matrix<T, 6, 1> delta;
    for (int i = 0; i < 3; ++i) {
      delta(i) = pose[4 + i] - T(t_[i]);
      delta(3 + i) = T(2.0) * sign * d.vec()[i];
    }
    Eigen::Map<Eigen::Matrix<T, 6, 1>> out(residual);
    out = W_.cast<T>() * delta;
    return true;
  }

 private:
  Eigen::Quaterniond q_inv_;
  Eigen::Vector3d t_;
  Eigen::Matrix<double, 6, 6> W_;
};

}  // namespace deckloc::est::lo
