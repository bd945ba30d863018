#pragma once
// hal::Backend that replays a KITTI odometry sequence (kitti_sequence.hpp has the layout).
//
// Timing assumptions (KITTI publishes no per-point lidar time):
// - times.txt holds the camera trigger times. The raw-data devkit readme says the cameras are
//   triggered when the Velodyne faces forward (in the driving direction), so a scan's time in
//   times.txt (or velodyne/times.txt) is taken to be its mid-sweep time. The scan stamp (HAL:
//   start of the sweep) is that time minus half of lidar_sweep_duration_s.
// - The HDL-64E spins clockwise seen from above, and KITTI's scans are cut at the rear: a sweep
//   starts pointing backwards, passes the left side (+y), faces forward (+x) at mid-sweep and ends
//   backwards again. With azimuth = atan2(y, x) in the lidar frame (x forward, y left) a point's
//   time offset from the sweep start is (pi - azimuth) / (2 pi) * lidar_sweep_duration_s, the
//   same model KISS-ICP's KITTI loader uses for deskewing. (Some converters assume the opposite
//   direction; lidar_spin selects it, and a recording made with such a lidar.)
// - Rings are not stored: every point has ring = hal::kRingUnknown and LidarInfo::beams = 0 -
//   unless the sequence is a deckloc recording with velodyne_ring_time/, whose recorded rings and
//   time offsets are used as they are (LidarInfo::beams = lidar_beams then).
// - imu.csv and groundtruth.tum, when present, give the IMU and the deck-frame ground truth.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hal/devices.hpp"
#include "sim_hal/replay/kitti_replay_devices.hpp"
#include "sim_hal/replay/kitti_scan_io.hpp"

namespace deckloc::sim {

struct KittiReplayOptions {
  std::string sequence_dir;       // required: the folder holding calib.txt, times.txt, image_0/...
  std::string ground_truth_file;  // optional override of the poses/NN.txt search
  bool use_camera = true;         // replay image_0/ (+ image_1/) when present
  bool use_lidar = true;          // replay velodyne/ when present
  hal::Pose3 T_body_camera;       // camera optical frame in the body frame, for ground truth
  double lidar_sweep_duration_s = 0.1;                   // > 0; one 360-degree sweep (10 Hz)
  SpinDirection lidar_spin = SpinDirection::kClockwise;  // HDL-64E; see the note above
  // KITTI files carry no range limits; reported in LidarInfo. Default: the HDL-64E rated range.
  double lidar_min_range_m = 0.0;
  double lidar_max_range_m = 120.0;
  int lidar_beams = 0;  // reported when the rings are recorded (velodyne_ring_time/)
  bool use_imu = true;  // replay imu.csv when present
};

class KittiReplayBackend final : public hal::Backend {
 public:
  // Throws std::runtime_error with a clear one-line message (naming the file) if the sequence
  // cannot be opened. A requested sensor that is absent is not an error: see notices().
  static std::unique_ptr<KittiReplayBackend> open(const KittiReplayOptions& options);

  const char* name() const override { return "kitti_replay"; }
  hal::RigDescription rig() const override { return rig_; }
  hal::StereoCamera* stereo_camera() override { return camera_.get(); }
  hal::Lidar* lidar() override { return lidar_.get(); }
  hal::Imu* imu() override { return imu_.get(); }  // KITTI itself has none; deckloc's imu.csv
  hal::GroundTruth* ground_truth() override { return ground_truth_.get(); }

  // What the user should be told at start-up: absent sensors, ignored ground truth.
  const std::vector<std::string>& notices() const { return notices_; }

 private:
  KittiReplayBackend() = default;
  void set_up_camera(KittiSequence& seq);
  void set_up_lidar(KittiSequence& seq, const KittiReplayOptions& options);
  void set_up_ground_truth(const KittiSequence& seq, const hal::Pose3& T_body_camera);

  hal::RigDescription rig_;
  std::unique_ptr<KittiStereoCamera> camera_;
  std::unique_ptr<KittiLidar> lidar_;
  std::unique_ptr<KittiGroundTruth> ground_truth_;
  std::unique_ptr<KittiImu> imu_;
  std::vector<std::string> notices_;
};

}  // namespace deckloc::sim
