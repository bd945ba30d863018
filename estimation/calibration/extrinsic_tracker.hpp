#pragma once
// Smoothing of the fused extrinsic over time with change detection: noise is averaged out, a
// mount shift is followed within a few updates.
//
// State: the extrinsic and its covariance P (of [dt, dw], perturbed_extrinsic()'s parametrisation).
// Between updates the mount may drift: P += Q (a random walk of process_*_sigma per update). Each
// fused measurement z with covariance R is tested by its Mahalanobis distance
// d^2 = v^T (P + R)^-1 v, v = z - x. Inside the gate it is fused (Kalman: x += K v, K = P (P+R)^-1).
// Outside it is held back as a possible outlier; `change_confirmations` consecutive measurements
// outside the gate mean the mount moved: the state restarts from the latest measurement (P = R),
// so the estimate follows the shift at once instead of creeping towards it at the rate Q allows.
#include <cstdint>

#include "estimation/calibration/extrinsic_estimate.hpp"

namespace deckloc::est::calib {

enum class ExtrinsicStatus {
  kConverging,        // not yet within the converged bounds
  kConverged,         // every axis' standard deviation within the converged bounds
  kTrackingChange,    // a change was detected; converging on the new mount
  kUnobservableAxes,  // after the warm-up, some axis is still known worse than the unobservable bounds
};

const char* to_string(ExtrinsicStatus s);

struct ExtrinsicTrackerConfig {
  // Mount drift per update (1 sigma), of the camera's centre and of its orientation
  // (mount_covariance() in extrinsic_estimate.hpp).
  double process_translation_sigma_m = 0.0005;
  double process_rotation_sigma_rad = 0.0002;
  // chi-square gate on d^2, 6 degrees of freedom: 22.46 is the 99.9 % quantile.
  double change_gate_chi2 = 22.46;
  int change_confirmations = 2;  // consecutive out-of-gate measurements that mean a change
  // Converged when every axis' standard deviation is below these (issue 6's accuracy targets).
  double converged_translation_std_m = 0.01;
  double converged_rotation_std_rad = 0.0035;  // 0.2 degrees
  // Unobservable when some axis stays above these after `warmup_updates`.
  double unobservable_translation_std_m = 0.05;
  double unobservable_rotation_std_rad = 0.0175;  // 1 degree
  int warmup_updates = 10;
};

struct ExtrinsicState {
  ExtrinsicEstimate estimate;
  ExtrinsicStatus status = ExtrinsicStatus::kConverging;
  std::int64_t updates = 0;          // measurements offered
  std::int64_t changes_detected = 0;
  std::int64_t rejected = 0;         // measurements held back outside the gate
  double last_mahalanobis2 = 0.0;
};

class ExtrinsicTracker {
 public:
  // Starts at the configured extrinsic with its (wide) prior covariance.
  ExtrinsicTracker(const ExtrinsicEstimate& initial, const ExtrinsicTrackerConfig& config = {});

  const ExtrinsicState& update(const ExtrinsicEstimate& measurement);
  // A mount change found by another test (the newest pairs alone, recent_pairs_change_test.hpp):
  // restart from `measurement` as after confirmed out-of-gate updates.
  const ExtrinsicState& restart_at_change(const ExtrinsicEstimate& measurement);
  const ExtrinsicState& state() const { return state_; }

 private:
  ExtrinsicStatus status_from_covariance() const;
  void restart_from(const ExtrinsicEstimate& measurement);
  void finish_update();

  ExtrinsicTrackerConfig config_;
  ExtrinsicState state_;
  int out_of_gate_run_ = 0;
  bool tracking_change_ = false;
  std::int64_t updates_since_restart_ = 0;
};

}  // namespace deckloc::est::calib
