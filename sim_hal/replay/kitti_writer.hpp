#pragma once
// Writes a sensor stream as a KITTI odometry sequence that KittiReplayBackend (and every KITTI
// tool) reads unchanged:
//   calib.txt                P0, P1 (stereo rigs), Tr (when T_camera_lidar is known)
//   image_0/, image_1/       NNNNNN.png, 8-bit gray
//   velodyne/                NNNNNN.bin, float32 x, y, z, intensity (time offsets and rings are
//                            not part of the format: a plain reader recomputes time from azimuth)
//   velodyne_ring_time/      NNNNNN.bin, each point's time offset and ring (kitti_scan_io.hpp),
//                            so deckloc's replay sees the scans exactly as recorded
//   imu.csv                  the IMU stream (kitti_imu_io.hpp), when there is one
//   times.txt                camera times (lidar times for a lidar-only recording); when camera
//                            and lidar times differ, image_0/times.txt and velodyne/times.txt too
//   poses/<name>.txt         KITTI ground truth: T_cam0start_cam0 at each image time
//   groundtruth.tum          the ground truth as given (T_deck_body), TUM: t tx ty tz qx qy qz qw
// A lidar scan is stamped with its sweep start (HAL) but KITTI times are mid-sweep (see
// kitti_replay_backend.hpp), so the writer records stamp + sweep_duration / 2.
// Times are written in seconds with 9 decimals: exact to the nanosecond for times below ~1e6 s.
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "hal/devices.hpp"

namespace deckloc::sim {

struct KittiWriterOptions {
  std::string out_dir;               // required; created (with parents) if missing
  std::string sequence_name = "00";  // ground truth goes to poses/<sequence_name>.txt
  hal::Pose3 T_body_camera;          // to turn body ground truth into KITTI cam0 poses
};

class KittiWriter {
 public:
  // Creates out_dir and writes calib.txt. The rig must describe the camera: KITTI's P0 is
  // mandatory. Throws std::runtime_error naming the file or folder on failure.
  KittiWriter(const KittiWriterOptions& options, const hal::RigDescription& rig);

  // Each call appends the next frame; stamps must increase. A stereo recording must keep its
  // right image in every frame. Throw std::runtime_error naming the file on failure.
  void write_stereo_frame(const hal::StereoFrame& frame);
  void write_lidar_scan(const hal::LidarScan& scan);
  // Ground truth at any rate covering the image times; poses/<name>.txt is interpolated at them.
  void write_ground_truth(const hal::PoseStamped& T_deck_body);
  void write_imu_sample(const hal::ImuSample& sample);

  // Writes the timestamp and ground-truth files. Must be called once, after the last frame;
  // nothing of them is written before (a recording cut short has frames but no times.txt).
  void finish();

 private:
  std::string create_sensor_folder(const char* folder);
  void write_timestamps() const;
  void write_ground_truth_files() const;

  KittiWriterOptions options_;
  std::vector<TimeNs> image_times_;
  std::vector<TimeNs> lidar_times_;  // mid-sweep
  std::vector<hal::PoseStamped> ground_truth_;
  std::optional<bool> stereo_;  // decided by the first frame
  std::ofstream imu_csv_;       // opened by the first IMU sample
  std::optional<TimeNs> last_imu_stamp_;
  bool finished_ = false;
};

}  // namespace deckloc::sim
