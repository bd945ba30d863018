#pragma once
// A small deterministic sequence in the KITTI layout for the README demo and the tests: a vehicle
// taxiing at ~1.5 m/s on a curved path over a textured flat ground with a few boxes on it, seen
// by a rectified stereo camera and a 16-beam lidar at 10 Hz, with ground truth. The same options
// and seed always give byte-identical files.
//
// Timing follows KITTI (kitti_replay_backend.hpp): frame i is at t = i / rate; the camera is
// triggered when the lidar faces forward, so lidar sweep i spans t +- half a sweep and one
// times.txt serves both sensors.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "hal/devices.hpp"
#include "sim_hal/synthetic/lidar_caster.hpp"
#include "sim_hal/synthetic/stereo_renderer.hpp"
#include "sim_hal/synthetic/synthetic_scene.hpp"
#include "sim_hal/synthetic/synthetic_trajectory.hpp"

namespace deckloc::sim {

struct SyntheticCameraOptions {
  int width = 640, height = 480;  // >= 1; the principal point is the image centre
  double focal_px = 500.0;        // > 0; fx = fy
  double baseline_m = 0.12;       // > 0; right camera at +x of the left (optical frame)
  double rate_hz = 10.0;          // > 0; also the lidar's sweep rate
  double mount_forward_m = 0.5;   // left camera position in the body frame
  double mount_height_m = 1.5;
  double pitch_down_deg = 5.0;  // optical axis below the horizon
  RenderOptions render;
};

struct SyntheticLidarOptions {
  SpinningLidarModel model;      // 16 beams, -15..+15 deg, 1 deg step, 0.3-100 m, 1 cm noise
  double mount_forward_m = 0.0;  // position in the body frame; axes aligned with the body
  double mount_height_m = 2.0;
};

struct SyntheticSequenceOptions {
  int frame_count = 100;             // >= 1; camera frames = lidar sweeps = ground-truth poses
  std::uint64_t seed = 1;            // the whole dataset is a function of the options and this seed
  std::string sequence_name = "00";  // ground truth goes to poses/<name>.txt
  TrajectoryOptions trajectory;
  SceneOptions scene;
  SyntheticCameraOptions camera;
  SyntheticLidarOptions lidar;
};

// The rig the sequence is recorded with: what a replay needs to interpret it (T_body_camera for
// ground truth) and what a test checks against.
struct SyntheticRig {
  PinholeCamera camera;
  double baseline_m = 0.0;
  Eigen::Isometry3d T_body_camera = Eigen::Isometry3d::Identity();  // left camera, optical frame
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();

  Eigen::Isometry3d T_camera_lidar() const { return T_body_camera.inverse() * T_body_lidar; }
  hal::RigDescription description(const SpinningLidarModel& lidar, double rate_hz) const;
};

SyntheticRig synthetic_rig(const SyntheticSequenceOptions& options);

// The scene the sequence is rendered from (boxes, textures): tests use it to check returns.
SyntheticScene synthetic_scene(const SyntheticSequenceOptions& options);

// Writes the sequence to out_dir (created if missing) through KittiWriter. Throws
// std::invalid_argument for invalid options and std::runtime_error naming the file on I/O errors.
void write_synthetic_sequence(const SyntheticSequenceOptions& options, const std::string& out_dir);

}  // namespace deckloc::sim
