#pragma once
// The aircraft taxis on the deck: its body stays at the deck's height and level with it, up to
// the gear's give and the airframe's shake. Nothing else in the graph observes the absolute
// height, roll or pitch (both odometries measure motion), so without this a slow error there or a
// step of the solver along that weak direction stays for good and, over the lever arm of the
// distance taxied, turns into a height error: nominal, whole run, the fused pitch stepped by 1.2°
// within 0.2 s at 68 s and the fused height fell 1.2 m while both odometries stayed level.
// r = [(t_z − z₀)/σ_h; u_x/σ_t; u_y/σ_t] with u = R·e_z the body's up axis in the deck frame.
#include <ceres/autodiff_cost_function.h>

#include <Eigen/Geometry>

#include "estimation/fusion/fusion_config.hpp"
#include "estimation/fusion/pose_factors.hpp"

namespace deckloc::est::fusion {

struct DeckContactFactor {
  DeckContactFactor(double height_m, const DeckContactConfig& config)
      : z0(height_m), inv_sigma_height(1.0 / config.sigma_height_m), inv_sigma_tilt(1.0 / config.sigma_tilt_rad) {}

  template <typename T>
  bool operator()(const T* node, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(node + 3);
    const Eigen::Matrix<T, 3, 1> up = q * Eigen::Matrix<T, 3, 1>(T(0), T(0), T(1));
    residual[0] = (node[2] - T(z0)) * T(inv_sigma_height);
    residual[1] = up.x() * T(inv_sigma_tilt);
    residual[2] = up.y() * T(inv_sigma_tilt);
    return true;
  }

  static ceres::CostFunction* create(double height_m, const DeckContactConfig& config) {
    return new ceres::AutoDiffCostFunction<DeckContactFactor, 3, kPoseParams>(new DeckContactFactor(height_m, config));
  }

  double z0;
  double inv_sigma_height;
  double inv_sigma_tilt;
};

}  // namespace deckloc::est::fusion
