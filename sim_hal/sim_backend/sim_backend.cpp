#include "sim_hal/sim_backend/sim_backend.hpp"

#include <cmath>
#include <stdexcept>

#include "sim_hal/replay/pose_conversions.hpp"
#include "sim_hal/sim_backend/sim_devices.hpp"

namespace deckloc::sim {
namespace {

// The hull is checked against the world along the whole taxi at this spacing in time: at the
// path's top speed of 3 m/s that is a pose every 0.3 m, finer than any crate.
constexpr double kPathCheckStepS = 0.1;

// One pass over the route, pose by pose, so the first collision found is also the earliest and
// its time and place can be named for the person editing the waypoints.
void refuse_colliding_path(const SimWorldState& s) {
  const auto steps = static_cast<std::size_t>(s.duration_s() / kPathCheckStepS);
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * kPathCheckStepS;
    const Eigen::Isometry3d pose = s.trajectory().taxi().T_D_B(t);
    const std::string hit = s.world().first_collision({pose}, s.scenario().hull);
    if (hit.empty()) continue;
    const Eigen::Vector3d p = pose.translation();
    throw std::runtime_error("scenario '" + s.scenario().name + "': the taxi path collides with " +
                             hit + " at t = " + std::to_string(t) + " s (x " +
                             std::to_string(p.x()) + ", y " + std::to_string(p.y()) +
                             " m in the deck frame)");
  }
}

}  // namespace

std::unique_ptr<SimBackend> SimBackend::open(const SimScenario& scenario) {
  auto state = std::make_shared<const SimWorldState>(scenario);
  refuse_colliding_path(*state);
  return std::unique_ptr<SimBackend>(new SimBackend(std::move(state)));
}

SimBackend::SimBackend(std::shared_ptr<const SimWorldState> state)
    : state_(std::move(state)),
      camera_(std::make_unique<SimStereoCamera>(state_)),
      lidar_(std::make_unique<SimLidar>(state_)),
      imu_(std::make_unique<SimImu>(state_)),
      ground_truth_(std::make_unique<SimGroundTruth>(state_)) {}

SimBackend::~SimBackend() = default;

hal::RigDescription SimBackend::rig() const {
  hal::RigDescription rig;
  rig.camera = camera_ ? std::optional<hal::CameraInfo>(static_cast<SimStereoCamera&>(*camera_).info())
                       : std::nullopt;
  rig.lidar = static_cast<SimLidar&>(*lidar_).info();
  // The installation's nominal extrinsic: what a calibration starts from, not the truth.
  const SimScenario& s = state_->scenario();
  rig.T_camera_lidar = pose_from_isometry(s.camera_mount.T_B_S_nominal.inverse() *
                                          s.lidar_mount.T_B_S_nominal);
  rig.has_imu = true;
  rig.has_ground_truth = true;
  return rig;
}

hal::Pose3 SimBackend::true_T_camera_lidar(TimeNs t) const {
  return pose_from_isometry(state_->T_camera_lidar(to_seconds(t)));
}

double SimBackend::duration_s() const { return state_->duration_s(); }

}  // namespace deckloc::sim
