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

void CameraMountStepTracker::extend_run(const Eigen::Isometry3d& camera, const Eigen::Isometry3d& lidar,
                                        const Matrix6d& lidar_covariance, const GyroRotation* gyro) {
  camera_run_ = camera_run_ * camera;
  lidar_run_ = lidar_run_ * lidar;
  // Summed in the run's frame: over a knock's half second the body turns by a degree or two.
  lidar_rotation_covariance_ += lidar_covariance.bottomRightCorner<3, 3>();
  if (gyro) {
    gyro_run_ = gyro_run_ * gyro->rotation;
    gyro_sigma_ += gyro->sigma;
  } else {
    gyro_covers_run_ = false;
  }
}

Eigen::Isometry3d CameraMountStepTracker::body_run() const {
  if (!gyro_covers_run_) return lidar_run_;
  // Two measurements of the rotation: the lidar's (x = 0 about its own) and the gyro's (x = r).
  const Eigen::AngleAxisd d(lidar_run_.linear().transpose() * gyro_run_);
  const Eigen::Vector3d r = d.angle() * d.axis();
  const Eigen::Vector3d gyro_information = gyro_sigma_.cwiseProduct(gyro_sigma_).cwiseInverse();
  const Eigen::Matrix3d information = lidar_rotation_covariance_.inverse() + Eigen::Matrix3d(gyro_information.asDiagonal());
  const Eigen::Vector3d x = information.ldlt().solve(gyro_information.cwiseProduct(r));
  Eigen::Isometry3d body = lidar_run_;
  body.linear() = lidar_run_.linear() * Eigen::AngleAxisd(x.norm(), x.norm() > 0 ? Eigen::Vector3d(x.normalized()) : Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return body;
}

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
                                                                MountStepEvent& event, const GyroRotation* gyro) {
  event = MountStepEvent::kNone;
  if (!config_.enabled) return std::nullopt;
  if (camera_blamed_by_gyro && state_ == State::kTooLong) return std::nullopt;
  if (camera_blamed_by_gyro && camera && lidar) {
    if (state_ != State::kCollecting) {
      // A new step while one is on trial: the trial's evidence is overtaken; keep the mount.
      state_ = State::kCollecting;
      intervals_ = 0;
      camera_run_ = lidar_run_ = Eigen::Isometry3d::Identity();
      gyro_run_ = Eigen::Matrix3d::Identity();
      lidar_rotation_covariance_ = Eigen::Matrix3d::Zero();
      gyro_sigma_ = Eigen::Vector3d::Zero();
      gyro_covers_run_ = true;
    }
    extend_run(*camera, *lidar, lidar_covariance, gyro);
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
    if (camera && lidar) extend_run(*camera, *lidar, lidar_covariance, gyro);
    const Eigen::Isometry3d S = body_run().inverse() * camera_run_;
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
