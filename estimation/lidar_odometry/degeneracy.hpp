#pragma once
// Degeneracy of a registration (Zhang, Kaess and Singh, "On degeneracy of optimization-based state
// estimation problems", ICRA 2016). The normal matrix H = J^T W J of the solve, in the tangent
// coordinates delta = [dt (m); dtheta (rad)] (translation first), is scaled so that rotation counts
// as displacement at a lever arm; its eigenvalues measure how well each direction is constrained.
// Directions below the threshold are degenerate: solution remapping projects the update onto the
// well-constrained subspace, P = V^-1 V_u (V the eigenvectors as rows, V_u with the degenerate rows
// zeroed), so a degenerate direction keeps its prediction instead of following noise. A solve with
// a motion prior can instead be left to weigh the scene's weak pull there, unless some direction
// is below a lower threshold (DegeneracyConfig::unobserved_eigenvalue, registration.hpp).
#include <array>

#include <Eigen/Core>

#include "estimation/lidar_odometry/lidar_odometry_config.hpp"

namespace deckloc::est::lo {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

enum class Axis : int { kX, kY, kZ, kRoll, kPitch, kYaw };
const char* to_string(Axis a);

struct DegeneracyReport {
  Vector6d eigenvalues = Vector6d::Zero();  // scaled normal matrix, ascending
  Vector6d weakest_direction = Vector6d::Zero();  // unit eigenvector of the smallest, [t; theta]
  Axis weakest_axis = Axis::kX;             // the dominant component of weakest_direction
  int degenerate_directions = 0;            // eigenvalues below the threshold
  Matrix6d projection = Matrix6d::Identity();  // P, acting on unscaled [dt; dtheta]
  int unobserved_directions = 0;               // eigenvalues below config.unobserved_eigenvalue
  bool degenerate() const { return degenerate_directions > 0; }
};

// H is the unscaled normal matrix in [dt; dtheta].
DegeneracyReport analyse_degeneracy(const Matrix6d& H, const DegeneracyConfig& config);

// sigma^2 H^-1 with the degenerate directions given config.degenerate_variance instead.
Matrix6d covariance_from_information(const Matrix6d& H, double sigma2, const DegeneracyConfig& config);

}  // namespace deckloc::est::lo
