#pragma once
// The fused pose's uncertainty as a user on deck reads it. Fusion keeps the covariance of a right
// perturbation in the body frame (se3_tangent.hpp: T ⊞ δ = T·(Exp(δθ), δt)); the aircraft's other
// computers want the 1-sigma of x and y along the deck's axes and of the heading. To first order
// T ⊞ δ moves the position by R·δt and turns the body by ω = R·δθ in deck axes, and the heading ψ
// of R = Rz(ψ)·Ry(θ)·Rx(φ) (the config's and DL_PoseAttitude's convention) changes by
// dψ = ω_z + tanθ·(cosψ·ω_x + sinψ·ω_y), from ω = ψ̇·e_z + θ̇·Rz·e_y + φ̇·Rz·Ry·e_x.
#include <Eigen/Geometry>

#include "estimation/fusion/se3_tangent.hpp"

namespace deckloc::est::fusion {

struct DeckPoseUncertainty {
  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Zero();  // deck x, y, z; m²
  double yaw_variance = 0.0;                                      // the heading ψ; rad²
};

// `covariance`: of [δt; δθ] in the body frame, as FusedPose carries it.
DeckPoseUncertainty deck_pose_uncertainty(const Eigen::Isometry3d& T_deck_body,
                                          const Matrix6d& covariance);

}  // namespace deckloc::est::fusion
