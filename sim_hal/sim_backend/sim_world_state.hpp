#pragma once
// What every simulated device shares: the scenario, the loaded world, and the motion models.
// Immutable after construction, so the devices can be read from the acquisition thread while
// nothing else changes it.
#include <memory>

#include "hal/time.hpp"
#include "sim_hal/motion/aircraft_trajectory.hpp"
#include "sim_hal/motion/sensor_mount.hpp"
#include "sim_hal/sim_backend/sim_scenario.hpp"

namespace deckloc::sim {

class SimWorldState {
 public:
  explicit SimWorldState(const SimScenario& scenario);

  const SimScenario& scenario() const { return scenario_; }
  const DeckWorld& world() const { return *world_; }
  const motion::AircraftTrajectory& trajectory() const { return trajectory_; }
  double duration_s() const { return duration_s_; }

  Eigen::Isometry3d T_D_camera(double t) const;
  Eigen::Isometry3d T_D_lidar(double t) const;
  Eigen::Isometry3d T_camera_lidar(double t) const;
  // The mean water surface and its flow, in D, at time t.
  SeaSurface sea_at(double t) const;
  // The scenario's lighting, changed where a lighting fault is active at t.
  SceneLighting lighting_at(double t) const;
  // The first fault of `kind` active at t, or nullptr.
  const SimFault* fault_at(SimFaultKind kind, double t) const;
  // A per-sample seed: the same scenario seed gives the same noise everywhere.
  std::uint64_t sample_seed(std::uint64_t stream, std::uint64_t index) const;

 private:
  SimScenario scenario_;
  std::unique_ptr<DeckWorld> world_;
  motion::AircraftTrajectory trajectory_;
  motion::SensorMount camera_mount_;
  motion::SensorMount lidar_mount_;
  double duration_s_ = 0.0;
};

// Sample k of a stream at `rate_hz`, in nanoseconds: exact, so streams line up.
inline TimeNs sample_time_ns(std::uint64_t k, double rate_hz) {
  return static_cast<TimeNs>(static_cast<double>(k) * 1e9 / rate_hz + 0.5);
}

}  // namespace deckloc::sim
