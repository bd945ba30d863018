#include "estimation/calibration/mount_step_detector.hpp"

#include <Eigen/Geometry>

#include "estimation/calibration/extrinsic_estimate.hpp"

namespace deckloc::est::calib {

double pair_rotation_residual(const MotionPair& pair, const Isometry3& X) {
  const Eigen::Matrix3d R = pair.A_camera.linear().transpose() * X.linear() *
                            pair.B_lidar.linear() * X.linear().transpose();
  return Eigen::AngleAxisd(R).angle();
}

bool MountStepDetector::survivable(const Isometry3& X0, const Isometry3& X1) const {
  const Eigen::Vector3d moved = camera_centre_in_lidar(X1) - camera_centre_in_lidar(X0);
  const double turned = Eigen::AngleAxisd(X1.linear() * X0.linear().transpose()).angle();
  return turned <= config_.max_rotation_rad && moved.norm() <= config_.max_translation_m;
}

std::optional<MountStep> MountStepDetector::add(const MotionPair& pair, const Isometry3& X) {
  if (config_.gate_rad <= 0) return std::nullopt;
  if (candidate_ && pair.t0_ns != t_end_ns_) candidate_ = false;  // a gap: no span crosses it
  if (pairs_since_step_ >= 0 && pairs_since_step_ < config_.pairs_between_steps) {
    ++pairs_since_step_;
    return std::nullopt;
  }
  if (!candidate_) {
    residual_ = pair_rotation_residual(pair, X);
    if (residual_ <= config_.gate_rad) return std::nullopt;
    candidate_ = true;
    X0_ = X;
    A_ = pair.A_camera;
    B_ = pair.B_lidar;
    t0_ns_ = pair.t0_ns;
    t_end_ns_ = pair.t1_ns;
    pairs_in_span_ = 1;
    pairs_after_ = 0;
    return std::nullopt;
  }
  A_ = A_ * pair.A_camera;
  B_ = B_ * pair.B_lidar;
  t_end_ns_ = pair.t1_ns;
  if (pairs_in_span_ < 2) {
    // The step's span: the candidate pair and this one. A step no mount survives is the
    // odometries failing: refused here, before the confirming pairs.
    ++pairs_in_span_;
    X1_ = stepped_mount();
    span_end_ns_ = pair.t1_ns;
    if (!survivable(X0_, X1_)) candidate_ = false;
    return std::nullopt;
  }
  // The span grown by one more pair must still disagree with the old mount (a frame that came back
  // does not) and give the same step (A X1 = X0 B over it: the pairs after the step fit X1; an
  // odometry whose rotation keeps straying does not).
  // Over the grown span R_X1 = R_A^-1 R_X0 R_B, so its rotation residual under X0 is the angle
  // between the stepped mount and X0.
  const Isometry3 X1_grown = stepped_mount();
  const double off_old_mount =
      Eigen::AngleAxisd(X1_grown.linear() * X0_.linear().transpose()).angle();
  const double step_change =
      Eigen::AngleAxisd(X1_grown.linear() * X1_.linear().transpose()).angle();
  if (off_old_mount <= config_.gate_rad || step_change > config_.fit_tolerance_rad) {
    candidate_ = false;
    return std::nullopt;
  }
  if (++pairs_after_ < config_.confirm_pairs) return std::nullopt;
  candidate_ = false;
  pairs_since_step_ = 0;
  MountStep step;
  step.T_camera_lidar = X1_;
  step.t0_ns = t0_ns_;
  step.t1_ns = span_end_ns_;
  step.residual_rad = residual_;
  step.pairs_after = static_cast<std::size_t>(pairs_after_);
  return step;
}

}  // namespace deckloc::est::calib
