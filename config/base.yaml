# Shared defaults that every deckloc config includes (`include: base.yaml`, or `../base.yaml` from
# config/scenarios/). An including file's keys override these: maps merge key by key, while the
# thread table and other sequences are replaced whole.
#
# This file is not a complete config by itself: it names no `backend:`, which each including
# file chooses (replay, sim or hardware). Keys and ranges: firmware_app/config/config_types.hpp.

loop:
  mode: lockstep        # lockstep: deterministic replay and sim; realtime: follow the wall clock
  max_duration_s: 0     # 0 = until the input ends or SIGINT/SIGTERM
  lock_memory: true     # mlockall where permitted; a warning where not
  pin_threads: true     # false: threads[].cpu and the bundle adjustment's cpu are not applied

# Every queue and pool is allocated once at start-up and never grows; a full queue drops its
# oldest entry and counts it.
capacity:
  stereo_frame_pool: 6
  lidar_scan_pool: 6
  camera_queue: 4
  lidar_queue: 4
  imu_queue: 256
  odometry_queue: 64
  calibration_queue: 128  # odometry motions to the calibration task, drained once per its period
  output_queue: 1024

# The static thread table for a 2-core machine. Core 0 carries acquisition, lidar odometry and
# fusion; core 1 visual odometry, calibration and output. Priorities are SCHED_FIFO (1..99, higher runs first;
# 0 = normal scheduling): acquisition never waits behind processing, fusion outranks the
# odometries so a fused pose is never late, calibration only runs in the idle time.
#   trigger sensor:   woken by its sensor;      period_ms must be 0
#   trigger queue:    woken by its input queue; period_ms must be 0
#   trigger periodic: woken every period_ms
#   deadline_ms 0 = the period, or the sample period of its input.
threads:
  - {name: acquisition, cpu: 0, priority: 60, trigger: sensor, period_ms: 0, deadline_ms: 0}
  - {name: visual_odometry, cpu: 1, priority: 50, trigger: queue, period_ms: 0, deadline_ms: 33}
  - {name: lidar_odometry, cpu: 0, priority: 55, trigger: queue, period_ms: 0, deadline_ms: 100}
  - {name: fusion, cpu: 0, priority: 58, trigger: queue, period_ms: 0, deadline_ms: 10}
  - {name: calibration, cpu: 1, priority: 10, trigger: periodic, period_ms: 1000, deadline_ms: 0}
  # 20 ms = 1 / output.pose_rate_hz below; change the two together.
  - {name: output, cpu: 1, priority: 40, trigger: periodic, period_ms: 20, deadline_ms: 0}

# Lidar odometry (LOAM, paper section 3.2; estimation/lidar_odometry/). Every key is optional;
# ranges in firmware_app/config/config_types.hpp (LidarOdometryTaskConfig).
visual_odometry:
  enabled: true
  # T_deck_body at the first frame (as for the lidar odometry below). The algorithm's parameters
  # are the documented defaults of estimation/visual_odometry/visual_odometry_config.hpp.
  initial_pose: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
  # Local bundle adjustment (eq. 12). thread: its own task, below tracking on the tracking core,
  # so tracking never waits for it (in lockstep a result is taken at the next keyframe, which
  # keeps runs deterministic); inline: after each keyframe inside the visual odometry task.
  bundle_adjustment: {mode: thread, cpu: 1, priority: 5}

lidar_odometry:
  enabled: true
  # T_deck_body at the first scan. Estimators never see ground truth; identity puts the deck
  # frame at the start pose (evaluation aligns with Umeyama either way).
  initial_pose: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
  deskew: true               # undistort each sweep with constant velocity, then with the solved motion
  map_every_n_scans: 1       # scan-to-map refinement every n-th scan
  edge_threshold: 0.015      # smoothness c (eq. 13) above: edge; a 90-degree corner gives ~0.025
  planar_threshold: 0.005    # c below: planar; a flat ring arc gives ~0.001
  edges_per_sector: 4        # strongest edges kept per sector (6 sectors per ring)
  planes_per_sector: 8       # flattest planar points kept per sector
  min_range_m: 1.0           # closer returns (the airframe) are ignored
  max_range_m: 100.0         # farther returns are too sparse to fit lines and planes
  huber_loss_m: 0.05         # robust loss scale on each point-to-line / point-to-plane distance
  edge_weight: 1.0           # point-to-line weight (edges carry the along-deck constraint)
  # Paint points: returns this many times brighter than their ring's surroundings (deck markings,
  # 0 = off), matched point-to-line against the map's painted lines with this weight (1.0 before:
  # lidar alone on nominal, seeds 1-12, first 60 s, 0.073 m ATE at 2.0 against 0.096 at 1.0;
  # estimation/lidar_odometry/lidar_odometry_config.hpp).
  paint_contrast: 2.5
  paint_weight: 2.0
  max_iterations: 10         # Ceres iterations per solve (3 re-associations)
  # A direction whose normal-matrix eigenvalue (rotation scaled at a 10 m lever) is below this is
  # degenerate: it keeps its prediction and the health says "degenerate along deck <axis>".
  degenerate_eigenvalue: 2.0
  # With the IMU-aided motion prior a solve keeps the prediction only when some direction is below
  # this (<= degenerate_eigenvalue); above it the prior weighs the scene's weak pull. 0.1 made the
  # lidar alone hold nominal's weakest deck far better (whole runs of seeds 1-10: 0.45 m ATE on
  # average against 1.15), but fused was worse where the lidar carries alone (camera_freeze 0.044
  # / 0.100 m against 0.035 / 0.091), and in a corridor the weak pull is the association's toward
  # what it matches against: the rig lagged 2.2 m in 3 s (unit tests). Unset, it is
  # degenerate_eigenvalue: every degenerate direction keeps its prediction.
  # unobserved_eigenvalue: 0.1
  # Bounded local map: a ring of this many keyframes, allocated at start-up. 24 (~48 m of deck)
  # made the lidar odometry alone better over whole runs (nominal 0.65 -> 0.32 m ATE, seed 2 1.18
  # -> 0.39 m, lidar_degenerate 2.00 -> 0.48 m; 36 gave 0.45 m) but fused lidar_degenerate worse
  # (0.091 -> 0.135 m: fusion lets a lidar biased along the deck through its gates), so 12 stays.
  map_keyframes: 12
  map_points_per_keyframe: 6000
  map_voxel_m: 0.4           # keyframe features downsampled on this grid
  keyframe_distance_m: 2.0   # a new keyframe after this much travel...
  keyframe_angle_deg: 5.0    # ...or this much rotation
  # Prediction between sweeps from the IMU (gyro rotation, accelerometer velocity change) when
  # sensors.imu is enabled, else constant velocity; 1 sigma of what it gets wrong against the deck
  # (the ship's tilt leaks ~0.1 m/s^2 of gravity, the ship's rotation adds to the gyro's rate).
  imu_aided: true
  imu_accel_error_mps2: 0.2
  imu_gyro_error_radps: 0.01
  # Deskew each sweep with the gyro's rotation within it, not at constant velocity: the airframe's
  # 1-5 Hz rocking reverses its rates within a sweep. Lidar alone, whole runs: roll and pitch
  # follow the rocking with a gain of 0.92 instead of 0.61-0.68 (nominal and rough_sea), their
  # residual 0.02 degrees RMS instead of 0.06 (rough_sea: 0.05 instead of 0.13-0.14).
  imu_deskew: true
  # The gyro reads the ship's roll and pitch too, which the deck does not show; the deskew takes
  # off the gyro's difference from the solved motion in the deck's plane, smoothed over this time
  # constant (s). rough_sea, lidar alone: attitude residual 0.05 degrees; 0.07-0.10 at 10 s.
  imu_deskew_correction_s: 0.5

# Camera-lidar calibration (paper section 2; estimation/calibration/). The MI keys are used by
# `deckloc calibrate`; the rest by the live calibration task of `deckloc run`, which solves hand-eye
# once per period of the `calibration` thread above. Ranges in firmware_app/config/config_types.hpp
# (CalibrationConfig).
calibration:
  max_frames: 5                   # scans (with their nearest images) in one MI histogram
  max_translation_offset_m: 0.20  # MI search box around the initial guess, per axis...
  max_rotation_offset_deg: 6.0    # ...and per rotation axis
  min_projected_points: 150       # fewer lidar points in the camera's view and MI refuses
  max_range_m: 40                 # farther returns are left out of MI (their intensity follows incidence)
  capture_blur_px: 24             # an extra coarsest MI level with this blur (0 = none)
  online: true                    # the live hand-eye calibration task of `deckloc run`
  window_pairs: 60                # motion pairs per solve, the latest (60 x 0.5 s: the last 30 s)
  pair_span_s: 0.5                # a motion pair spans at least this long
  max_interpolation_gap_s: 0.25   # camera poses are not interpolated across longer gaps
  min_new_pairs: 2                # new pairs since the last solve before the next one
  rotation_sigma_deg: 0.115       # 1 sigma of one odometry motion (whitens hand-eye residuals)
  translation_sigma_m: 0.01
  change_gate_chi2: 22.46         # tracker gate (6 dof, 99.9 %); outside it twice = a mount change
  change_confirmations: 2
  recent_change_pairs: 8          # each solve tests its newest pairs alone against the rest of the
  recent_change_gate_chi2: 16.27  # window (0 = off), on X's rotation (3 dof, 99.9 %)
  # A knock: one pair's rotation off the estimate by more than step_gate_deg (0 = off; half the
  # 2 degree knock of extrinsic_shift), still off and giving the same step over step_confirm_pairs
  # more pairs, restarts the estimate at the knocked mount with this 1 sigma.
  step_gate_deg: 1.0
  step_confirm_pairs: 2
  step_translation_sigma_m: 0.03
  step_rotation_sigma_deg: 0.2
  # A direction whose 1 sigma from the window's motions alone exceeds these is held where the
  # estimate has it (taxiing: the translation and the rotation about the direction of travel).
  hold_translation_std_m: 0.05    # 0 = translation never held
  hold_rotation_std_deg: 1.0      # 0 = rotation never held
  apply_to_fusion: false          # hand the estimate to fusion when converged / tracking a change (off:
                                  # CI-size extrinsic_shift, handed over after the knock, fused 0.036 /
                                  # 0.080 m against 0.033 / 0.071 with fusion's own mount step)
  write_overlay: true             # overlay.png: the scan at overlay_at_s on its camera frame...
  overlay_at_s: 10                # ...drawn at the end of the run with the latest estimate

# Fusion (paper section 4; estimation/fusion/): a Ceres factor graph over lidar-rate nodes with
# the lidar's scan-to-scan and scan-to-map motions and the camera's frames composed over each node
# interval, each weighted by its covariance; a sensor whose motion fails its own health, the motion
# model (eq. 17) or the chi-square gate against the other is left out until it has passed
# readmit_intervals intervals. Ranges in firmware_app/config/config_types.hpp (FusionTaskConfig).
fusion:
  enabled: true
  initial_pose: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}  # T_deck_body at the first node
  window_nodes: 10              # fixed-lag window (1 s at 10 Hz; p99 update 1.7 ms CPU, 20: 3.1 ms)
  motion_sigma_xy_m: 0.25       # eq. 17 sigma on x and y per node interval (lidar scatter ~0.09 m)
  motion_sigma_yaw_deg: 1.5     # eq. 17 sigma on yaw per node interval
  motion_min_probability: 0.75  # the paper's threshold on p(S)
  disagreement_gate_sigma: 3.09 # chi-square gate on the two sensors' disagreement: 99.9 %
  disagreement_window_intervals: 10 # the same gate on their motions over this many intervals (0 = off)
  # When the two disagree over an interval, the gyro's rotation over it (sensors.imu) picks the one
  # that turned wrong; its error against the deck is the ship's rate (rough_sea: 3 / 2 mrad per
  # 0.1 s about body x / y from roll and pitch, up to 0.66 mrad about z from its yaw). A camera it
  # blames has its mount's step followed: the camera's motion there against the lidar's, kept if
  # it fits the next 2 s.
  gyro_arbiter: true
  gyro_rate_error_horizontal_deg_s: 2.0
  gyro_rate_error_vertical_deg_s: 0.3
  camera_mount_step: true
  # The gyro's rotation between nodes as a factor too: it holds the heading while one odometry
  # carries the pose alone (camera_freeze, visual_degraded). About z it errs against the deck by
  # the ship's yaw (simulator, moderate / rough sea: 1.5 / 4.6 mrad RMS over 1 s, 6.4 / 19 mrad
  # over 10 s) and its own bias; weighed as white noise of this rate (3.3 mrad over 1 s). At 0.2
  # the fused heading followed the rough sea's yaw (heading NEES 6.1; estimation/fusion/
  # fusion_config.hpp). About x and y by the ship's rate above.
  gyro_factor: true
  gyro_factor_rate_error_vertical_deg_s: 0.6
  readmit_intervals: 5          # consecutive passing intervals before a failed sensor is used again
  visual_weak_is_failure: true  # visual odometry "weak" (few features) leaves the camera out
  visual_covariance_scale: 1.0  # scale on the visual odometry's reported covariances
  lidar_covariance_scale: 1.0   # scale on the lidar odometry's reported covariances
  lidar_map_factors: true       # scan-to-map motions instead of scan-to-scan (off: the lidar alone is
                                # its scan-to-scan motions; camera_freeze fused 1.85 m instead of 0.18)
  max_iterations: 10            # Ceres iterations per node
  # Each odometry's trajectory ties to the nodes through its own frame (estimation/fusion/
  # fusion_config.hpp): white noise per node around it, and a random walk of that frame. Measured
  # on nominal: the camera's interval motions err by ~7 mm and 0.2 mrad, the lidar's by ~21 mm and
  # 2.5 mrad (constant-velocity deskew does not follow the airframe's shake within a sweep); the
  # camera's heading wanders ~0.2 deg over 40 s (modelled when the lidar's wandered +-0.5 deg
  # within 10 s; now less, below).
  # The walk over an interval also takes the reported translation's covariance times
  # reported_walk_scale, its rotation's times reported_rotation_walk_scale: the lidar's per-sweep
  # errors are as large as it reports but persist (along the deck, lag-1 correlation 0.65-0.74;
  # over 10 sweeps 3-5 times the variance of independent errors).
  # The headings as measured (full size, the ship yawing; RMS error of the heading's change over
  # 0.1 / 1 / 10 / 16 s): the camera's 0.11 / 0.21 / 0.60 / 0.72 mrad on nominal and 0.11 / 0.17 /
  # 0.25 / 0.25 on rough_sea (at CI size, half the image: 0.30 / 0.52 / 1.23 / 1.78); the lidar's
  # 1.0 / 1.2 / 2.6 / 3.7 on nominal and 1.8 / 2.5 / 5.4 / 8.3 on rough_sea. At CI size the
  # camera reports 0.25 mrad about z per interval and the lidar 0.28; taken once per interval, the
  # camera's would walk 2.5 mrad in 10 s, but it tracks against keyframes, so its errors do not
  # add up frame by frame (reported_rotation_walk_scale 0.2: 1.1 mrad). Its walk of 0.01
  # deg/sqrt(s) covers its drift over whole runs (lidar_degenerate: 3 mrad in 95 s; at 0.006 the
  # heading's NEES there was 1.97). Modelled so (camera 1.3 mrad over 10 s, lidar ~4), the lidar
  # beats the gyro through a camera outage (10.5 mrad over 10 s, above) and the camera keeps the
  # heading when both are there. Modelled as before (camera ~3 mrad over 10 s, lidar ~10 with its
  # reported rotation four times over), full-size camera_freeze's heading turned 4.6 mrad with the
  # ship through its freeze (0.083 / 0.166 m, now 0.046 / 0.106); with only the lidar's as
  # measured, its long-run drift leaked into rough_sea (0.057 / 0.129 m). README's table has the
  # rest.
  # The walks' sizes, measured on whole full-size runs (nominal, rough_sea, lidar_degenerate): the
  # error of each trajectory's motion over 1-16 s, beyond its white noise, grows as 0.005-0.0064
  # m/sqrt(s) for the camera and 0.035-0.10 for the lidar (0.035 on nominal). The camera's was
  # 0.025, four times its measured walk: the fused covariance grew to 0.54 m by 90 s of nominal
  # while the error stayed under 0.1 m, and the fused path leaned on the lidar more than it should.
  visual_error: {pose_sigma_m: 0.005, pose_sigma_deg: 0.017, drift_m_per_sqrt_s: 0.006, drift_deg_per_sqrt_s: 0.01, reported_walk_scale: 1, reported_rotation_walk_scale: 0.2}
  lidar_error: {pose_sigma_m: 0.015, pose_sigma_deg: 0.06, drift_m_per_sqrt_s: 0.035, drift_deg_per_sqrt_s: 0.05, reported_walk_scale: 4, reported_rotation_walk_scale: 1}
  # The aircraft on the deck: each node's height (that of initial_pose) and tilt held softly.
  # Nothing else observes them; without it the fused pitch once stepped 1.2 deg on nominal and the
  # height fell 1.2 m. The simulated body stays within 3 mm and 0.2 deg of it.
  deck_contact: {enabled: true, sigma_height_m: 0.05, sigma_tilt_deg: 0.5}

output:
  pose_rate_hz: 50          # forward-predicted pose output rate
  write_groundtruth: true   # groundtruth.tum, when the input knows it
  write_report: true        # report.html

# CAN output (config/deckloc.dbc; firmware_app/config/can_config.hpp has the ranges). Off by
# default: a machine without a CAN interface runs unchanged. The pose group goes out with each new
# pose of pose_stream (at most pose_rate_hz); the status messages at their own rates.
can:
  enabled: false
  interface: can0            # vcan0 in the HIL tests
  fd: false                  # open the socket for CAN FD (deckloc's messages are classic)
  pose_stream: fused         # fused|lidar|visual|predicted (output.pose_rate_hz; then raise pose_rate_hz)
  pose_rate_hz: 10           # the fused pose comes at the lidar rate
  health_rate_hz: 5
  calibration_rate_hz: 1
  timing_rate_hz: 10         # one task per frame: each task every 0.6 s
  queue_rate_hz: 10          # one queue per frame
  heartbeat_rate_hz: 10
  tx_queue_frames: 64        # frames waiting while the kernel's queue is full
  tx_deadline_ms: 50         # a waiting frame older than this is dropped (counted)
  reconnect_interval_ms: 500
