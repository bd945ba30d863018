#pragma once
// The tangent-space conventions fusion uses everywhere: a pose or a relative motion T is perturbed
// on the right, T ⊞ δ = T · (Exp(δθ), δt) with δ = [δt; δθ] (translation first, as the odometry
// messages carry their covariances). A covariance in this space is the uncertainty of T expressed
// in T's own ("to") frame. The helpers map such covariances through frame changes (extrinsics),
// compositions (chaining visual frames into a lidar interval) and fractions of a motion.
#include <Eigen/Geometry>

#include "estimation/geometry/rigid_transform.hpp"  // est::skew, [v]x

namespace deckloc::est::fusion {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// [t; rotation vector] of T: the translation as is and the rotation's axis-angle (a "pseudo-log",
// exact for the rotation; adequate for the short motions between nodes).
Vector6d log_of(const Eigen::Isometry3d& T);
// Inverse of log_of.
Eigen::Isometry3d exp_of(const Vector6d& xi);

// Adjoint of X for right perturbations, translation first: X·Exp(δ)·X⁻¹ = Exp(Ad_X δ) to first
// order, Ad_X = [[R, [p]x R], [0, R]] for X = (R, p).
Matrix6d adjoint_of(const Eigen::Isometry3d& X);

// A motion measured in a sensor frame S expressed in the body frame B through the mount
// T_body_sensor: B = X·A·X⁻¹, Σ_B = Ad_X Σ_A Ad_Xᵀ.
Eigen::Isometry3d to_body_frame(const Eigen::Isometry3d& T_body_sensor, const Eigen::Isometry3d& A);
Matrix6d covariance_to_body_frame(const Eigen::Isometry3d& T_body_sensor, const Matrix6d& cov);
// A direction [t; θ] of the sensor's tangent space mapped the same way (not normalised).
Vector6d direction_to_body_frame(const Eigen::Isometry3d& T_body_sensor, const Vector6d& d);

// Covariance of A·B for independent A and B: (A·Exp(a))(B·Exp(b)) = A·B·Exp(Ad_{B⁻¹} a + b).
Matrix6d compose_covariance(const Matrix6d& cov_a, const Eigen::Isometry3d& B, const Matrix6d& cov_b);

// The fraction s ∈ [0, 1] of a motion: rotation by s·θ about the same axis, translation s·t
// (constant velocity over the motion's interval).
Eigen::Isometry3d fraction_of(const Eigen::Isometry3d& T, double s);

// The square-root information L (LᵀL = Σ⁻¹) of a covariance, after symmetrising it; a covariance
// that is not positive definite gets `floor_variance` added to its diagonal first, so a caller
// never divides by zero.
Matrix6d sqrt_information_of(const Matrix6d& cov, double floor_variance);

}  // namespace deckloc::est::fusion
