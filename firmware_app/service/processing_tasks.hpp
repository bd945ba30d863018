#pragma once
// The tasks downstream of acquisition. Each is a loop that waits on its wake-up, handles one
// input, records its run time, and reports that the input has left the pipeline.
//
// The estimators plug in here as their issues land. Lidar odometry (#4, lidar_odometry_task.cpp)
// keeps the IMU samples for its prediction between scans and publishes relative motions
// (scan-to-scan, scan-to-map) with covariance to fusion, T_deck_body to lo.tum and its health
// (ok / degenerate along a deck axis / lost) to health.csv; visual
// odometry (#5, visual_odometry_task.cpp) frame-to-frame motions, vo.tum and its health (ok /
// weak / lost). Fusion (#7, fusion_task.cpp) turns both into the fused T_deck_body at lidar rate
// (fused.tum, the kFused stream) and its health. Calibration (#6, calibration_task.cpp) pairs the
// two odometries' motions from its own queue, solves hand-eye over a sliding window once per
// period and publishes T_camera_lidar with covariance and status to fusion (Pipeline's seqlock
// slot, taken when calibration.apply_to_fusion) and extrinsic.csv.
#include <cstdio>

#include <Eigen/Geometry>

#include "estimation/lidar_odometry/lidar_odometry_config.hpp"
#include "firmware_app/service/pipeline.hpp"

namespace deckloc::app {

// The lidar mount T_body_lidar: the dataset's camera-lidar extrinsic (KITTI Tr) with the
// configured camera mount when the backend gives one, otherwise the configured lidar mount.
Eigen::Isometry3d body_lidar_of(const ServiceConfig& cfg, const hal::RigDescription& rig);

// The lidar odometry's configuration from the service's: the lidar_odometry section, the lidar's
// own limits, the beam count the backend reports (0: rings recovered from elevation), and the
// IMU-aided prediction's mount and gravity (the benchmark runs the library with it too).
est::lo::LidarOdometryConfig lidar_odometry_config_of(const ServiceConfig& cfg, const hal::RigDescription& rig);

// A HAL IMU sample as the lidar odometry's prediction takes it (seconds, Eigen vectors).
est::lo::InertialSample inertial_sample_of(const hal::ImuSample& s);
// Whether the lidar odometry's prediction takes the IMU samples (the acquisition sends them to it
// only then).
bool imu_aids_lidar_odometry(const ServiceConfig& cfg);
// Whether the fusion task takes the IMU's gyro (fusion.gyro_arbiter with an IMU).
bool gyro_aids_fusion(const ServiceConfig& cfg);

// An odometry's health row for health.csv (through the output queue).
inline void send_estimator_health(Pipeline& p, TimeNs stamp, EstimatorId estimator, EstimatorState state,
                                  const char* reason) {
  EstimatorHealthSample e;
  e.stamp = stamp;
  e.estimator = estimator;
  e.state = state;
  e.reason.assign(reason);
  p.send_output(e);
}

// DL_ModeRequest for an odometry task, before each input (`what`: "scan", "frame"): whether the
// input is processed. A paused odometry says so once and skips its inputs; at the first input
// after the pause `restart()` starts a new map at the latest pose (a reset asked for during the
// pause is that restart) and the resumption is reported.
template <typename Restart>
bool follow_mode_for_odometry(Pipeline& p, PauseWatch& pause, ResetWatch& resets, EstimatorId estimator,
                              TimeNs stamp, const char* what, Restart&& restart) {
  char text[150];
  switch (pause.next()) {
    case PauseWatch::Step::kRun:
      return true;
    case PauseWatch::Step::kResume:
      restart();
      resets.take();
      std::snprintf(text, sizeof text, "resuming (mode %s): a new map from this %s at the latest pose",
                    to_string(pause.mode()), what);
      send_estimator_health(p, stamp, estimator, EstimatorState::kPaused, text);
      return true;
    case PauseWatch::Step::kPause:
      std::snprintf(text, sizeof text, "paused (mode %s): %ss are not processed", to_string(pause.mode()), what);
      send_estimator_health(p, stamp, estimator, EstimatorState::kPaused, text);
      return false;
    case PauseWatch::Step::kPaused:
      return false;
  }
  return true;
}

void run_visual_odometry_task(Pipeline& p);
void run_lidar_odometry_task(Pipeline& p);
void run_fusion_task(Pipeline& p);
void run_calibration_task(Pipeline& p);

}  // namespace deckloc::app
