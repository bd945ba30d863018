#pragma once
// Parameters of the sliding-window fusion (paper §4, Algorithm 1 and eq. 17). Every default is the
// value the service uses when its `fusion:` section omits the key (config/base.yaml states them),
// except the odometries' error models (FusionConfig::visual_error, lidar_error below).
#include <cstddef>

namespace deckloc::est::fusion {

struct MotionModelTestConfig {
  // Eq. 17: p(S) = exp(-Δx²/2σ_xy²)·exp(-Δy²/2σ_xy²)·exp(-Δyaw²/2σ_yaw²), where Δ is the difference
  // between a sensor's motion over the latest node interval and the fused motion over the one
  // before (the deck motion model is constant velocity). The paper's 1/(√(2π)σ) factor is left
  // out so that p(S) = 1 for a motion exactly on the model and the 0.75 threshold is a probability.
  // Per node interval (0.1 s at 10 Hz). The lidar odometry's scan-to-map motions scatter by ~9 cm
  // along the deck from one interval to the next on the simulator's nominal deck, which a
  // stricter sigma would call failures.
  double sigma_xy_m = 0.25;
  double sigma_yaw_rad = 0.026;    // 1.5 degrees
  double min_probability = 0.75;   // the paper's threshold: below it the sensor has failed
};

// How one odometry's trajectory errs (sliding_window_graph.hpp): white noise around a
// trajectory that drifts as a random walk. Measured on the simulator's nominal deck (20 s,
// per 0.1 s node interval against the truth): the camera's interval motions err by 7/6/4 mm
// (x/y/z) and 0.2 mrad, the lidar's by 21/9/12 mm and 2.5/2.6/1.4 mrad (roll/pitch/yaw) — far
// more than the lidar's reported covariance (1.5 mm in z): constant-velocity deskew cannot follow
// the airframe's shake within a sweep. An interval's error is the difference of two pose errors,
// so the pose sigmas are those figures over √2. The walk: on whole full-size runs the camera's
// motion over 1-16 s errs beyond its white noise by 0.005-0.0064 m per √s (nominal, rough_sea,
// lidar_degenerate), the lidar's by 0.035-0.10.
struct OdometryErrorConfig {
  double pose_sigma_translation_m = 0.005;
  double pose_sigma_rotation_rad = 0.0003;
  double drift_translation_m_per_sqrt_s = 0.006;
  double drift_rotation_rad_per_sqrt_s = 0.0005;
  // The trajectory's walk over an interval takes the odometry's reported covariance times this.
  // An odometry whose errors persist from one interval to the next walks by more than their
  // independent sum: the lidar's per-sweep translation errors, each as large as it reports, are
  // correlated along the deck (lag-1 coefficient 0.65-0.74 on nominal and rough_sea), and their
  // sum over 10 sweeps has 3-5 times the variance of independent ones (1.7-2.5 across the deck).
  double reported_walk_scale = 1.0;
  // The same for the reported rotation. The service takes the lidar's once and the camera's a
  // fifth: the camera tracks against keyframes, so its per-frame rotation errors do not add up
  // (config/base.yaml has the headings as measured).
  double reported_rotation_walk_scale = 1.0;
};

// The body on the deck (deck_contact_factor.hpp): a soft prior on every node's height (that of
// the initial pose) and tilt. The simulated aircraft's body stays within 3 mm and 0.2 degrees
// of it (gear and shake); the sigmas leave room for a real deck's camber and the gear's give.
struct DeckContactConfig {
  bool enabled = true;
  double sigma_height_m = 0.05;
  double sigma_tilt_rad = 0.0087;  // 0.5 degrees
};

// The gyro as the third witness of a disagreement (gyro_rotation_buffer.hpp): when the two
// sensors fail the chi-square gate on an interval, each one's rotation is tested against the
// gyro's over the same interval (3-dof chi-square, the same gate). When exactly one fails that
// test it is the one left out; otherwise the covariance rule decides as without a gyro. The gyro
// turns with the ship as well as with the aircraft on its deck, which the odometries do not see:
// its rate error against the deck is the ship's roll and pitch rate about horizontal axes, its
// yaw rate about the vertical. Measured per 0.1 s interval against the camera's rotation (full
// size, before the simulated ship yawed): nominal 1.0 / 0.7 mrad RMS about body x / y and
// 0.15 mrad about z, rough_sea 3.0 / 2.0 / 0.2 mrad; the ship's yaw adds 0.16 / 0.47 mrad RMS
// about z (its sea state's), inside the 0.52 mrad per 0.1 s below.
struct GyroArbiterConfig {
  bool enabled = true;
  double deck_rate_error_horizontal_radps = 0.035;  // 1 sigma about body x and y (2 degrees/s)
  double deck_rate_error_vertical_radps = 0.0052;   // about body z (0.3 degrees/s)
  std::size_t capacity = 256;                       // samples held (2.5 s at 100 Hz)
  double max_gap_s = 0.05;                          // longer between samples: rotation unknown
};

// A step of the camera's mount found by the gyro (camera_mount_step.hpp): the camera's motion
// over the intervals the gyro blamed it on, against the lidar's, is the step; the mount moves by
// it, and from then on the camera's composed motion is compared with the lidar's through the new
// mount and the old until one fits clearly better: if the old, the step is undone.
struct CameraMountStepConfig {
  bool enabled = true;
  int max_step_intervals = 5;        // a longer run of blamed intervals is a failure, not a knock
  double max_rotation_rad = 0.17;    // larger steps (10 degrees, 0.3 m) are not taken
  double max_translation_m = 0.3;
  int min_trial_intervals = 20;      // 2 s at 10 Hz before the first verdict
  int max_trial_intervals = 150;     // 15 s: still undecided, the step stays
  double trial_chi2_margin = 9.0;    // one mount fits better by this (3 sigma on 1 dof)
};

// The gyro's rotation between consecutive nodes as a factor of its own, besides its part as a
// witness. The odometries' headings wander (the lidar's 0.15 / 0.24 degrees RMS over 10 s on the
// full-size nominal / rough_sea runs, the camera's ~0.04); the gyro's, against the deck, by the
// ship's yaw and its own bias and noise. The ship's yaw dominates and is not white: the simulator's
// moderate sea swings the hull 0.3 degrees at 15 s, so the gyro's heading against the deck errs by
// 0.16 / 1.5 / 6.4 mrad RMS over 0.1 / 1 / 10 s, the rough sea's by 0.47 / 4.6 / 19 mrad (before
// the ship yawed, the simulator's errors were 0.11-0.15 mrad per 0.1 s and 0.4-1.0 mrad over 1 s,
// and 0.2 degrees/s was the white noise that fitted). Weighed as white noise of 0.6 degrees/s (1.05
// mrad per 0.1 s, 3.3 mrad over 1 s): the moderate sea's yaw over the window's 1 s inside it, the
// rough sea's at 0.7 sigma. Measured at CI size with the yawing ship: 0.2 degrees/s left the fused
// heading following the rough sea's yaw (+-0.4 degrees at its 15 s period, heading NEES 6.1, 84 %
// inside the 95 % ellipse, 0.057 / 0.102 m); 0.4 / 0.6 / 1.2 degrees/s gave rough_sea 0.032 / 0.030
// / 0.031 m ATE with heading NEES 0.73 / 0.26 / 0.12, camera_freeze 0.042 / 0.046 / 0.053 m. About
// the body's horizontal axes the ship's roll and pitch are in it (2-3 mrad per 0.1 s), which the
// deck does not show: weighed by that, it adds little there.
struct GyroFactorConfig {
  bool enabled = true;
  double rate_error_horizontal_radps = 0.035;  // 1 sigma about body x and y (2 degrees/s)
  double rate_error_vertical_radps = 0.0105;   // about body z (0.6 degrees/s)
};

struct FusionConfig {
  // Nodes kept in the window; when a new node would exceed it, the oldest is marginalised into a
  // prior on the next one. Fixed at start-up: nothing grows with run length.
  int window_nodes = 10;  // 1 s at 10 Hz: p99 update 1.7 ms CPU under load (bench_fusion); 20 nodes: 3.1 ms
  // Expected node spacing (the lidar's scan period); nodes are made from the visual odometry
  // alone at this spacing while no scan arrives.
  double node_period_s = 0.1;
  // A measurement whose end stamps lie within this of a node's stamp attaches to that node.
  double stamp_tolerance_s = 0.02;
  MotionModelTestConfig motion_model;
  // Chi-square gate on the disagreement of the two sensors' motions over one node interval,
  // given both covariances: the quantile at this many standard normal deviations (3.09: 99.9 %),
  // turned into a chi-square threshold for the number of observed directions (Wilson–Hilferty).
  // Wider gates (3.3-4.5) improved every whole run (nominal 0.097 -> 0.066 m ATE at 4.5): the
  // lidar odometry drifts for a second or two and then corrects itself against its map in one
  // sweep (rough_sea at 28.8 s: +0.24 m and -0.46 degrees, then back), and this gate takes the
  // drift but leaves out the correction. But from 3.3 up the lidar_degenerate CI run lets in a
  // lidar 2.5 m off (5.5 s, chi2 21.7 of 20.7 here) and ends 0.055 / 0.115 m instead of 0.043 /
  // 0.083 m; the drift-then-correct pattern wants a test on the position, not a wider gate.
  double disagreement_gate_z = 3.09;
  // When the gate fires, the sensor with the lower p(S) (further from the motion model) is left
  // out if the two differ by more than this; within it, the noisier one along the disagreement.
  // Where the motion really changes both leave the model, and the one further from it is the one
  // that sees the change: at the step in yaw rate that starts rough_sea's turn (61 s) the camera
  // had p 0.78 and the lidar odometry, lagging the step by 0.4 degrees, 0.86. With a margin of 0
  // the camera was left out and the fused position jumped 0.3 m; whole runs (replayed fusion
  // inputs): rough_sea 0.413 -> 0.177 m ATE, extrinsic_shift 0.369 -> 0.185 m, the other five
  // scenarios unchanged, with 0.1 (1.0, the covariances always deciding: 0.177 / 0.182 m, but a
  // lidar that follows a moving object with a millimetre covariance would then win).
  double disagreement_probability_margin = 0.1;
  // The same gate on the two sensors' motions composed over this many consecutive node intervals
  // (window_disagreement_test.hpp; at most 32, 0 = off): a bias of every interval that stays
  // inside the per-interval gate adds up over the window. When it fires, the sensor whose own
  // covariance explains the disagreement best is left out.
  int disagreement_window_intervals = 10;
  GyroArbiterConfig gyro;
  GyroFactorConfig gyro_factor;
  CameraMountStepConfig camera_mount_step;
  // Re-admission hysteresis: a failed sensor is admitted again after this many consecutive node
  // intervals in which all its tests pass.
  int readmit_intervals = 5;
  // The visual odometry's weak state (few features) counts as a failure of its own health.
  bool visual_weak_is_failure = true;
  // A node waits at most this long (in data time of the lidar) for the visual increments that
  // cover it; after that it is solved without them.
  double visual_wait_s = 0.15;
  // A gap in the scans waits at most this long (lidar data time past the node the gap leaves
  // uncovered) for visual frames to carry nodes across it; after that, or at once when there is
  // no camera, the scan after the gap is the next node, its motion spanning the gap. Longer than
  // the visual odometry's lag behind the lidar, so that a camera that is there is waited for.
  double visual_gap_wait_s = 1.0;
  // A visual motion that spans more than this (the first after a tracking loss or a frozen
  // camera) does not describe one node interval and is not used.
  double max_visual_span_s = 0.25;
  // Scale factors on the reported covariances (an odometry's own covariance is usually too
  // optimistic: it ignores correlated errors).
  double visual_covariance_scale = 1.0;
  double lidar_covariance_scale = 1.0;
  // Scan-to-map motions as factors: over exactly one node interval they replace that interval's
  // scan-to-scan motion (a refinement of it, not an independent measurement); over several
  // intervals (map_every_n_scans > 1) they add a factor of their own. On by default: without
  // them the lidar alone is its scan-to-scan motions, which scatter by ~0.27 m per interval on
  // the simulator's deck; camera_freeze (48 s, 960x540) then gave fused ATE 1.85 m (0.18 m with
  // them over 55 s). With them the nominal deck is worse (20 s: 0.065 m against 0.025 m without;
  // visual alone 0.019 m): they pass the gates more often and carry the lidar's along-deck bias.
  bool use_lidar_map_factors = true;
  // The odometries' error models (see OdometryErrorConfig). The library's defaults, which the
  // unit tests' synthetic streams assume; the service's, measured at full size with the ship
  // yawing, are in config/base.yaml. The drifts from nominal's whole run when these were set: the
  // camera's heading wandered by ~0.2 degrees over 40 s, the lidar's by ±0.5 degrees within 10 s;
  // both positions by 0.15-0.25 m over 45 s.
  OdometryErrorConfig visual_error{0.005, 0.0003, 0.025, 0.0005};
  OdometryErrorConfig lidar_error{0.015, 0.002, 0.035, 0.0026, 4.0};
  // A sensor's trajectory starts (first use, or use again after it was left out) at the fused
  // pose this loosely: its own pose factors then place it.
  double trajectory_open_sigma_translation_m = 1.0;
  double trajectory_open_sigma_rotation_rad = 0.1;
  // Variance added along a degenerate direction of the lidar: leaves only that direction out.
  double degenerate_variance = 1e4;
  // When no sensor passes for an interval, a constant-velocity factor with these per-interval
  // standard deviations keeps the graph connected (and the covariance grows honestly).
  double coast_sigma_translation_m = 0.3;
  double coast_sigma_rotation_rad = 0.03;
  // Standard deviations of the prior on the first node (the configured initial pose).
  double initial_sigma_translation_m = 1e-3;
  double initial_sigma_rotation_rad = 1e-4;
  DeckContactConfig deck_contact;
  int max_iterations = 10;  // Ceres iterations per update
};

}  // namespace deckloc::est::fusion
