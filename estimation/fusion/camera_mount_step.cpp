#include "estimation/fusion/camera_mount_step.hpp"

namespace deckloc::est::fusion {
namespace {

double angle_of(const Eigen::Isometry3d& T) { return Eigen::AngleAxisd(T.linear()).angle(); }

// The Mahalanobis distance² between two composed motions' translations (in a's frame), given
// the sum of both covariances.
double translation_chi2(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const Matrix6d& covariance) {
  const Eigen::Vector3d d = (a.inverse() * b).translation();
  return d.dot(covariance.topLeftCorner<3, 3>().ldlt().solve(d));
}

}  // namespace

const char* to_string(MountStepEvent e) {
  switch (e) {
    case MountStepEvent::kNone: return "none";
    case MountStepEvent::kStepApplied: return "camera mount step applied (on trial)";
    case MountStepEvent::kStepConfirmed: return "camera mount step confirmed";
    case MountStepEvent::kStepUndone: return "camera mount step undone (the old mount fits better)";
  }
  return "?";
}

std::optional<Eigen::Isometry3d> CameraMountStepTracker::update(bool camera_blamed_by_gyro,
                                                                const Eigen::Isometry3d* camera,
                                                                const Eigen::Isometry3d* lidar,
                                                                const Matrix6d& camera_covariance,
                                                                const Matrix6d& lidar_covariance,
                                                                MountStepEvent& event) {
  event = MountStepEvent::kNone;
  if (!config_.enabled) return std::nullopt;
  if (camera_blamed_by_gyro && state_ == State::kTooLong) return std::nullopt;
  if (camera_blamed_by_gyro && camera && lidar) {
    if (state_ != State::kCollecting) {
      // A new step while one is on trial: the trial's evidence is overtaken; keep the mount.
      state_ = State::kCollecting;
      intervals_ = 0;
      camera_run_ = lidar_run_ = Eigen::Isometry3d::Identity();
    }
    camera_run_ = camera_run_ * *camera;
    lidar_run_ = lidar_run_ * *lidar;
    // A camera at odds with the gyro for longer is failing, not knocked.
    if (++intervals_ > config_.max_step_intervals) state_ = State::kTooLong;
    return std::nullopt;
  }
  if (state_ == State::kTooLong) {
    state_ = State::kIdle;
    return std::nullopt;
  }
  if (state_ == State::kCollecting) {
    // The first interval after the run still belongs to it: the visual frame that straddles its
    // start carries the rest of the knock, too little of it for the gyro to blame.
    if (camera && lidar) {
      camera_run_ = camera_run_ * *camera;
      lidar_run_ = lidar_run_ * *lidar;
    }
    const Eigen::Isometry3d S = lidar_run_.inverse() * camera_run_;
    if (angle_of(S) > config_.max_rotation_rad || S.translation().norm() > config_.max_translation_m) {
      state_ = State::kIdle;
      return std::nullopt;
    }
    step_ = S;
    state_ = State::kTrial;
    intervals_ = 0;
    camera_run_ = lidar_run_ = Eigen::Isometry3d::Identity();
    camera_covariance_ = lidar_covariance_ = Matrix6d::Zero();
    event = MountStepEvent::kStepApplied;
    return S;
  }
  if (state_ == State::kTrial && camera && lidar) {
    camera_covariance_ = compose_covariance(camera_covariance_, *camera, camera_covariance);
    lidar_covariance_ = compose_covariance(lidar_covariance_, *lidar, lidar_covariance);
    camera_run_ = camera_run_ * *camera;
    lidar_run_ = lidar_run_ * *lidar;
    if (++intervals_ < config_.min_trial_intervals) return std::nullopt;
    // Through the old mount the camera would have reported S⁻¹·M·S.
    const Eigen::Isometry3d camera_old = step_.inverse() * camera_run_ * step_;
    // One covariance for both: the two mounts differ by a rotation of a few degrees.
    const Matrix6d sum = camera_covariance_ + lidar_covariance_;
    const double with_step = translation_chi2(camera_run_, lidar_run_, sum);
    const double without = translation_chi2(camera_old, lidar_run_, sum);
    trial_chi2_with_ = with_step;
    trial_chi2_without_ = without;
    // A sequential test: it goes on until one mount fits clearly better, and the gyro's evidence
    // stands when the motion never tells them apart (the aircraft standing still).
    if (with_step - without > config_.trial_chi2_margin) {
      state_ = State::kIdle;
      event = MountStepEvent::kStepUndone;
      return step_.inverse();
    }
    if (without - with_step > config_.trial_chi2_margin || intervals_ >= config_.max_trial_intervals) {
      state_ = State::kIdle;
      event = MountStepEvent::kStepConfirmed;
    }
  }
  return std::nullopt;
}

}  // namespace deckloc::est::fusion
