#pragma once
// Follows a sudden step of the camera's mount (a knock) from the intervals in which the gyro
// blamed the camera (FusionEstimator::decide). Over such a run of intervals the camera, mapped
// into the body frame through the old mount X, reports M = B·X'·X⁻¹ for a true body motion B and
// new mount X' (the frames' motions telescope: C = X⁻¹·B·X'; the run is taken with the interval
// after it, where the frame that straddles its end may carry the knock's rest); the lidar
// measures B. So the step is
//   S = X'·X⁻¹ = B⁻¹·M,   X' = S·X,
// and afterwards the camera's motions through X' are right again. A camera whose rotation was
// wrong for another reason (a bad frame) would be "corrected" wrongly, so the step is on trial:
// from min_trial_intervals on, the camera's motions since the step, composed, are compared with
// the lidar's under both mounts (through X the camera would report S⁻¹·M'·S), on the
// translation's Mahalanobis distance under both composed covariances, until one fits clearly
// better (by trial_chi2_margin): the old one, and the step is undone; undecided after
// max_trial_intervals, it stays. The body's rotation over the run is the lidar's and, where the
// gyro covers every interval of it, the gyro's, each weighed by its covariance: about the vertical
// the gyro errs by ~0.5 mrad over the run where the lidar's rotation errs by ~2 mrad, and that
// error goes whole into the step (a yaw of the mount turns every later camera translation).
// Pure and fixed-size.
#include <optional>

#include <Eigen/Geometry>

#include "estimation/fusion/fusion_config.hpp"
#include "estimation/fusion/fusion_types.hpp"
#include "estimation/fusion/se3_tangent.hpp"

namespace deckloc::est::fusion {

// The gyro's rotation over one interval (body frame) and its error about each body axis (1 sigma,
// right perturbation): the ship's rate times the interval, which is steady over a run of a few
// intervals, so a run's sigmas add (not their squares).
struct GyroRotation {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d sigma = Eigen::Vector3d::Ones();
};

class CameraMountStepTracker {
 public:
  explicit CameraMountStepTracker(const CameraMountStepConfig& config) : config_(config) {}

  // One node interval. camera / lidar: their body-frame motions over it (the camera's through
  // the mount in use; nullptr when a sensor has none, or the lidar's is degenerate) and their
  // covariances;
  // camera_blamed_by_gyro: the gyro sided with the lidar against the camera on it; gyro: its
  // rotation over the interval (nullptr when it has none). Returns the correction C to apply to
  // the mount (T_body_camera ← C·T_body_camera) and sets `event`.
  std::optional<Eigen::Isometry3d> update(bool camera_blamed_by_gyro, const Eigen::Isometry3d* camera,
                                          const Eigen::Isometry3d* lidar, const Matrix6d& camera_covariance,
                                          const Matrix6d& lidar_covariance, MountStepEvent& event,
                                          const GyroRotation* gyro = nullptr);
  // Forgets any step in progress or on trial (the mount was set from outside).
  void reset() { state_ = State::kIdle; }
  // The last trial's chi-square of the camera against the lidar through the new and the old mount.
  double trial_chi2_with_step() const { return trial_chi2_with_; }
  double trial_chi2_without_step() const { return trial_chi2_without_; }

 private:
  // kTooLong: blamed for longer than a knock lasts; nothing is taken until the blame ends.
  enum class State { kIdle, kCollecting, kTrial, kTooLong };
  CameraMountStepConfig config_;
  State state_ = State::kIdle;
  int intervals_ = 0;
  Eigen::Isometry3d camera_run_ = Eigen::Isometry3d::Identity(), lidar_run_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d step_ = Eigen::Isometry3d::Identity();
  // Over the run: the gyro's composed rotation, the lidar's summed rotation covariance and the
  // gyro's summed sigmas, and whether the gyro covered every interval of it.
  Eigen::Matrix3d gyro_run_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d lidar_rotation_covariance_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d gyro_sigma_ = Eigen::Vector3d::Zero();
  bool gyro_covers_run_ = true;
  // Adds one interval to the run.
  void extend_run(const Eigen::Isometry3d& camera, const Eigen::Isometry3d& lidar, const Matrix6d& lidar_covariance,
                  const GyroRotation* gyro);
  // The body's motion over the run: the lidar's, its rotation joined with the gyro's.
  Eigen::Isometry3d body_run() const;
  Matrix6d camera_covariance_ = Matrix6d::Zero(), lidar_covariance_ = Matrix6d::Zero();
  double trial_chi2_with_ = 0, trial_chi2_without_ = 0;
};

}  // namespace deckloc::est::fusion
