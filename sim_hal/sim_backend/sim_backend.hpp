#pragma once
// The `sim` backend of the HAL: the deck world seen by the simulated stereo camera, spinning
// lidar and IMU of an aircraft taxiing on a moving ship, with ground truth. Samples are produced
// on demand at their own times (lock-step friendly): the camera at its frame rate, the lidar
// sweep by sweep, the IMU at 100 Hz, ground truth at its own rate.
#include <memory>
#include <string>

#include "hal/devices.hpp"
#include "sim_hal/sim_backend/sim_scenario.hpp"

namespace deckloc::sim {

class SimWorldState;

class SimBackend final : public hal::Backend {
 public:
  // Loads the scene and checks the taxi path against it: a path whose hull touches an object
  // is refused with std::runtime_error naming the object and the time.
  static std::unique_ptr<SimBackend> open(const SimScenario& scenario);
  ~SimBackend() override;

  const char* name() const override { return "deck_sim"; }
  hal::RigDescription rig() const override;
  hal::StereoCamera* stereo_camera() override { return camera_.get(); }
  hal::Lidar* lidar() override { return lidar_.get(); }
  hal::Imu* imu() override { return imu_.get(); }
  hal::GroundTruth* ground_truth() override { return ground_truth_.get(); }

  // The true extrinsic at time t (mount vibration and shifts included), for the outputs.
  hal::Pose3 true_T_camera_lidar(TimeNs t) const;
  double duration_s() const;

 private:
  explicit SimBackend(std::shared_ptr<const SimWorldState> state);

  std::shared_ptr<const SimWorldState> state_;
  std::unique_ptr<hal::StereoCamera> camera_;
  std::unique_ptr<hal::Lidar> lidar_;
  std::unique_ptr<hal::Imu> imu_;
  std::unique_ptr<hal::GroundTruth> ground_truth_;
};

}  // namespace deckloc::sim
