#include "estimation/calibration/extrinsic_tracker.hpp"

#include "estimation/calibration/mutual_information_calibration.hpp"

namespace deckloc::est::calib {

const char* to_string(ExtrinsicStatus s) {
  switch (s) {
    case ExtrinsicStatus::kConverging: return "converging";
    case ExtrinsicStatus::kConverged: return "converged";
    case ExtrinsicStatus::kTrackingChange: return "tracking a change";
    case ExtrinsicStatus::kUnobservableAxes: return "unobservable axes";
  }
  return "unknown";
}

ExtrinsicTracker::ExtrinsicTracker(const ExtrinsicEstimate& initial, const ExtrinsicTrackerConfig& config)
    : config_(config) {
  state_.estimate = initial;
  state_.estimate.valid = true;
}

ExtrinsicStatus ExtrinsicTracker::status_from_covariance() const {
  const Vector6 std_dev = state_.estimate.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  const bool converged = (std_dev.head<3>().array() <= config_.converged_translation_std_m).all() &&
                         (std_dev.tail<3>().array() <= config_.converged_rotation_std_rad).all();
  if (converged) return ExtrinsicStatus::kConverged;
  const bool unobservable = (std_dev.head<3>().array() > config_.unobservable_translation_std_m).any() ||
                            (std_dev.tail<3>().array() > config_.unobservable_rotation_std_rad).any();
  if (unobservable && updates_since_restart_ >= config_.warmup_updates) return ExtrinsicStatus::kUnobservableAxes;
  return tracking_change_ ? ExtrinsicStatus::kTrackingChange : ExtrinsicStatus::kConverging;
}

const ExtrinsicState& ExtrinsicTracker::update(const ExtrinsicEstimate& z) {
  ++state_.updates;
  if (!z.valid) return state_;
  ++updates_since_restart_;
  Matrix6& P = state_.estimate.covariance;
  // The mount drifts in its centre and its orientation independently (mount_covariance()): a
  // diagonal [dt, dw] noise would loosen the tie between a rotation and the translation that
  // keeps the camera's centre, and the rotations' updates would then move the centre.
  P += mount_covariance(state_.estimate.T_camera_lidar, config_.process_translation_sigma_m,
                        config_.process_rotation_sigma_rad);

  const Vector6 v = extrinsic_difference(z.T_camera_lidar, state_.estimate.T_camera_lidar);
  const Matrix6 S = P + z.covariance;
  const Eigen::LDLT<Matrix6> S_ldlt(S);
  state_.last_mahalanobis2 = v.dot(S_ldlt.solve(v));
  if (state_.last_mahalanobis2 > config_.change_gate_chi2) {
    ++state_.rejected;
    if (++out_of_gate_run_ < config_.change_confirmations) {
      state_.status = status_from_covariance();
      return state_;
    }
    restart_from(z);  // the mount moved
  } else {
    out_of_gate_run_ = 0;
    const Matrix6 K = S_ldlt.solve(P).transpose();  // P S^-1 (P, S symmetric)
    state_.estimate.T_camera_lidar = perturbed_extrinsic(state_.estimate.T_camera_lidar, K * v);
    P = (Matrix6::Identity() - K) * P;
    P = 0.5 * (P + P.transpose());
  }
  finish_update();
  return state_;
}

const ExtrinsicState& ExtrinsicTracker::restart_at_change(const ExtrinsicEstimate& z) {
  ++state_.updates;
  if (!z.valid) return state_;
  restart_from(z);
  finish_update();
  return state_;
}

void ExtrinsicTracker::restart_from(const ExtrinsicEstimate& z) {
  out_of_gate_run_ = 0;
  ++state_.changes_detected;
  tracking_change_ = true;
  updates_since_restart_ = 1;
  state_.estimate.T_camera_lidar = z.T_camera_lidar;
  state_.estimate.covariance = z.covariance;
}

void ExtrinsicTracker::finish_update() {
  state_.status = status_from_covariance();
  if (state_.status == ExtrinsicStatus::kConverged) tracking_change_ = false;
}

}  // namespace deckloc::est::calib
