#pragma once
// The HAL devices of a KITTI sequence replay: each plays one indexed stream in time order. A
// frame that cannot be read returns kError (error() names the file) and the stream moves on.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "hal/devices.hpp"
#include "sim_hal/replay/kitti_scan_io.hpp"
#include "sim_hal/replay/kitti_sequence.hpp"

namespace deckloc::sim {

class KittiStereoCamera final : public hal::StereoCamera {
 public:
  // `info` carries the image size of the first left image; every frame must have that size.
  KittiStereoCamera(KittiStream left, std::optional<KittiStream> right, hal::CameraInfo info);

  hal::CameraInfo info() const override { return info_; }
  hal::ReadStatus read(hal::StereoFrame& out) override;
  std::optional<TimeNs> next_sample_time() override;
  const std::string& error() const override { return error_; }

 private:
  bool read_image(const std::string& path, hal::ImageBuffer& out);

  KittiStream left_;
  std::optional<KittiStream> right_;
  hal::CameraInfo info_;
  std::size_t next_frame_ = 0;
  std::string error_;
};

class KittiLidar final : public hal::Lidar {
 public:
  // ring_time_folder: velodyne_ring_time/ of a deckloc recording (per-point ring and time read
  // from there), or empty (time from azimuth, ring unknown).
  KittiLidar(KittiStream stream, hal::LidarInfo info, SweepModel sweep, std::string ring_time_folder);

  hal::LidarInfo info() const override { return info_; }
  hal::ReadStatus read(hal::LidarScan& out) override;
  // The sweep start: the timestamp file's time minus half a sweep (see kitti_replay_backend.hpp).
  std::optional<TimeNs> next_sample_time() override;
  std::optional<TimeNs> next_available_time() override;  // the end of the sweep
  const std::string& error() const override { return error_; }

 private:
  TimeNs sweep_start(std::size_t scan) const { return stream_.times[scan] - half_sweep_; }

  KittiStream stream_;
  hal::LidarInfo info_;
  SweepModel sweep_;
  std::string ring_time_folder_;
  TimeNs half_sweep_ = 0;
  std::size_t next_scan_ = 0;
  std::string error_;
};

// The IMU stream of imu.csv, read whole at open.
class KittiImu final : public hal::Imu {
 public:
  explicit KittiImu(std::vector<hal::ImuSample> samples) : samples_(std::move(samples)) {}

  hal::ReadStatus read(hal::ImuSample& out) override;
  std::optional<TimeNs> next_sample_time() override;
  const std::string& error() const override { return error_; }

 private:
  std::vector<hal::ImuSample> samples_;
  std::size_t next_ = 0;
  std::string error_;  // validated at open; reads never fail
};

class KittiGroundTruth final : public hal::GroundTruth {
 public:
  explicit KittiGroundTruth(std::vector<hal::PoseStamped> poses) : poses_(std::move(poses)) {}

  hal::ReadStatus read(hal::PoseStamped& out) override;
  std::optional<TimeNs> next_sample_time() override;
  const std::string& error() const override { return error_; }

 private:
  std::vector<hal::PoseStamped> poses_;
  std::size_t next_pose_ = 0;
  std::string error_;  // ground truth is validated at open; reads never fail
};

// KITTI poses T_cam0start_cam0(t) as body poses in the deck frame D := body at the first pose:
//   T_D_body(t) = T_body_cam * T_cam0start_cam0(t) * T_body_cam^-1.
// Poses are first re-expressed relative to the first one (a no-op for official files, whose first
// pose is the identity), so D is the first body pose even for ground truth from elsewhere.
std::vector<hal::PoseStamped> deck_poses_from_kitti(const KittiGroundTruthPoses& ground_truth,
                                                    const hal::Pose3& T_body_camera);

}  // namespace deckloc::sim
