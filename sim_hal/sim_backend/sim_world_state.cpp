#include "sim_hal/sim_backend/sim_world_state.hpp"

#include <stdexcept>

#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim {

SimWorldState::SimWorldState(const SimScenario& scenario)
    : scenario_(scenario),
      world_(DeckWorld::load(scenario.scene_file)),
      trajectory_(scenario.trajectory),
      camera_mount_(scenario.camera_mount),
      lidar_mount_(scenario.lidar_mount) {
  const double taxi_s = trajectory_.taxi().duration_s();
  duration_s_ = scenario.duration_s > 0 ? scenario.duration_s : taxi_s;
}

Eigen::Isometry3d SimWorldState::T_D_camera(double t) const {
  return trajectory_.T_D_B(t) * camera_mount_.T_B_S(t);
}

Eigen::Isometry3d SimWorldState::T_D_lidar(double t) const {
  return trajectory_.T_D_B(t) * lidar_mount_.T_B_S(t);
}

Eigen::Isometry3d SimWorldState::T_camera_lidar(double t) const {
  return camera_mount_.T_B_S(t).inverse() * lidar_mount_.T_B_S(t);
}

// The water is the plane z_W = 0. With p_W = R p_D + o (T_W_D), points of D on it satisfy
// (R^T e_z) . p_D + o_z = 0: normal R^T e_z, offset o_z. The water moves past the deck at minus
// the ship's velocity, seen in D.
SeaSurface SimWorldState::sea_at(double t) const {
  const motion::Kinematics deck = trajectory_.deck_in_world(t);
  const Eigen::Matrix3d R = deck.T_a_b.linear();
  SeaSurface sea;
  sea.normal_D = R.transpose() * Eigen::Vector3d::UnitZ();
  sea.offset_m = deck.T_a_b.translation().z();
  sea.time_s = t;
  const Eigen::Vector3d flow_D = -(R.transpose() * deck.velocity_a);
  sea.flow_D = flow_D.head<2>();
  return sea;
}

SceneLighting SimWorldState::lighting_at(double t) const {
  SceneLighting lighting = scenario_.lighting;
  if (const SimFault* f = fault_at(SimFaultKind::kLightingChange, t)) lighting.condition = f->lighting;
  return lighting;
}

const SimFault* SimWorldState::fault_at(SimFaultKind kind, double t) const {
  for (const SimFault& f : scenario_.faults) {
    if (f.kind == kind && f.active_at(t)) return &f;
  }
  return nullptr;
}

std::uint64_t SimWorldState::sample_seed(std::uint64_t stream, std::uint64_t index) const {
  return derive_seed(derive_seed(scenario_.seed, stream), index);
}

}  // namespace deckloc::sim
