# Fusion scenario check (label "scenario"): one scenario of config/scenarios/ at a size that fits
# CI — the camera at half resolution, the run cut to CI_DURATION_S, and the scenario's fault or
# mount shift moved into that span (same kind, earlier and shorter; the table below) — then the
# fused trajectory against the ground truth: SE(3)-aligned ATE RMSE and maximum error within
# this scenario's bounds. The bounds are regressions of what this size measured, with margin;
# the issue's targets (0.05 m / 0.07 m RMSE, 0.10 m max) are for the whole runs, which
# toolchain/scenario_accuracy.sh measures and the README's table shows.
# Run: ctest --test-dir BUILD -L scenario -R fusion
# Inputs: -DDECKLOC=path/to/deckloc -DSOURCE_DIR=repo -DOUT_DIR=scratch directory -DSCENARIO=name
include(${CMAKE_CURRENT_LIST_DIR}/fusion_scenario_run.cmake)

set(CI_DURATION_S 25)
set(overrides "sim.camera_scale=0.5" "sim.duration_s=${CI_DURATION_S}")
# Bounds: the issue's targets where this size meets them with margin, else what this size
# measured (fused ATE / max, metres; the runs are lock-step, so they repeat exactly) plus about
# a quarter. Measured with the simulated lidar firing at a new phase every sweep, the IMU's
# turn-on bias, the gyro factor, the lidar's walk scale and the camera's measured walk (0.006
# m/sqrt(s)): nominal 0.014/0.034, rough_sea 0.037/0.066, visual_degraded 0.037/0.088,
# lidar_dropout 0.016/0.048, camera_freeze 0.056/0.117 (the lidar alone through the 8 s freeze,
# its along-track scale; 0.024/0.078 with the phase fixed, from which a bound of 0.115 came;
# 0.055/0.114 with the camera's walk at 0.025, four times the measured; of the 28 CI-size and
# full-size figures the measured walk makes 25 better and these two and extrinsic_shift's
# full-size ATE worse), extrinsic_shift 0.033/0.071 (the gyro blames the
# knocked camera and its mount's step is followed), lidar_degenerate 0.040/0.076. With the ship
# yawing and the headings modelled as measured (config/base.yaml fusion.*_error): nominal
# 0.016/0.042, rough_sea 0.025/0.053, visual_degraded 0.029/0.071, lidar_dropout 0.020/0.057,
# camera_freeze 0.048/0.104, extrinsic_shift 0.032/0.068, lidar_degenerate 0.039/0.075. With
# the lidar odometry's edges on a 0.7 m grid and paint weight 2 (lidar_odometry_config.hpp):
# nominal 0.016/0.041, rough_sea 0.025/0.057, visual_degraded 0.031/0.069, lidar_dropout
# 0.019/0.052, camera_freeze 0.026/0.062, extrinsic_shift 0.019/0.052, lidar_degenerate
# 0.036/0.070.
set(max_ate_m 0.05)
set(max_error_m 0.10)
if(SCENARIO STREQUAL "camera_freeze")
  list(APPEND overrides "sim.faults=[{kind: camera_freeze, start_s: 10, duration_s: 8}]")
  set(max_ate_m 0.07)
  set(max_error_m 0.12)
elseif(SCENARIO STREQUAL "lidar_dropout")
  list(APPEND overrides "sim.faults=[{kind: lidar_dropout, start_s: 10, duration_s: 8}]")
  set(max_ate_m 0.07)
elseif(SCENARIO STREQUAL "visual_degraded")
  list(APPEND overrides "sim.faults=[{kind: lighting, start_s: 10, duration_s: 10, lighting: night}]")
elseif(SCENARIO STREQUAL "extrinsic_shift")
  list(APPEND overrides
       "sim.mount_shifts=[{sensor: camera, start_s: 10, ramp_s: 0.2, xyz_m: [0.03, -0.03, 0.0283], rpy_deg: [1.2, -1.0, 1.2]}]")
endif()

set(out ${OUT_DIR}/${SCENARIO})
fusion_scenario_run(${out} ${SCENARIO} "${overrides}")
fusion_scenario_eval(${out} fused fused)
fusion_scenario_eval(${out} vo vo)
fusion_scenario_eval(${out} lo lo)
message(STATUS "${SCENARIO} (${CI_DURATION_S} s, camera at half size): fused ATE ${fused_ate} m, max ${fused_max} m; "
               "vo ATE ${vo_ate} m; lo ATE ${lo_ate} m")
if(fused_ate STREQUAL "-")
  message(FATAL_ERROR "${SCENARIO}: the run wrote no fused.tum")
endif()
if(fused_ate GREATER max_ate_m)
  message(FATAL_ERROR "${SCENARIO}: fused ATE RMSE ${fused_ate} m exceeds ${max_ate_m} m")
endif()
if(fused_max GREATER max_error_m)
  message(FATAL_ERROR "${SCENARIO}: fused max error ${fused_max} m exceeds ${max_error_m} m")
endif()

# The uncertainty fusion reports with its poses (fused_uncertainty.csv, CAN's DL_PoseQuality)
# must not be optimistic: the aircraft's other computers would trust a bad pose. Of the
# horizontal errors (unaligned, as the covariance describes them) at least min_inside_95 inside
# their 95 % ellipse (0.95 when honest). Measured at this size: 1.000 on all seven (mean NEES
# 0.13-0.50, pessimistic: 2 is honest); with the camera's walk taken from its measured drift alone
# (fusion.visual_error.reported_walk_scale 0.01) 0.49 on rough_sea and 0.59 on lidar_degenerate.
set(min_inside_95 0.90)
file(READ ${out}/metrics.json metrics)
string(JSON inside ERROR_VARIABLE no_consistency
       GET "${metrics}" accuracy fused.tum covariance_consistency fraction_within_95_percent_ellipse)
string(JSON nees ERROR_VARIABLE no_nees GET "${metrics}" accuracy fused.tum covariance_consistency mean_horizontal_nees)
if(no_consistency OR inside STREQUAL "null")
  message(FATAL_ERROR "${SCENARIO}: metrics.json judges no reported uncertainty of fused.tum")
endif()
message(STATUS "${SCENARIO}: fused uncertainty: ${inside} of the errors inside their 95 % ellipse, "
               "mean horizontal NEES ${nees} (2 if honest)")
if(inside LESS min_inside_95)
  message(FATAL_ERROR "${SCENARIO}: only ${inside} of the fused errors inside their reported 95 % ellipse "
                      "(at least ${min_inside_95}): the reported uncertainty is optimistic")
endif()
