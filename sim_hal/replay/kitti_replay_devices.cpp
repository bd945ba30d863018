#include "sim_hal/replay/kitti_replay_devices.hpp"

#include <filesystem>

#include "sim_hal/replay/kitti_image_io.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::sim {

KittiStereoCamera::KittiStereoCamera(KittiStream left, std::optional<KittiStream> right,
                                     hal::CameraInfo info)
    : left_(std::move(left)), right_(std::move(right)), info_(info) {}

std::optional<TimeNs> KittiStereoCamera::next_sample_time() {
  if (next_frame_ >= left_.times.size()) return std::nullopt;
  return left_.times[next_frame_];
}

bool KittiStereoCamera::read_image(const std::string& path, hal::ImageBuffer& out) {
  if (!read_gray_png(path, out, error_)) return false;
  // Intrinsics were reported for the first image's size; a frame of another size would be
  // silently mis-projected downstream.
  if (out.width() != info_.width || out.height() != info_.height) {
    error_ = path + ": image " + std::to_string(out.width()) + "x" + std::to_string(out.height()) +
             " differs from the sequence's " + std::to_string(info_.width) + "x" +
             std::to_string(info_.height);
    out.clear();
    return false;
  }
  return true;
}

hal::ReadStatus KittiStereoCamera::read(hal::StereoFrame& out) {
  if (next_frame_ >= left_.times.size()) return hal::ReadStatus::kEndOfStream;
  const std::size_t frame = next_frame_++;
  out.stamp = left_.times[frame];
  out.seq = frame;
  out.right.clear();
  if (!read_image(left_.files[frame], out.left)) return hal::ReadStatus::kError;
  if (right_ && !read_image(right_->files[frame], out.right)) {
    out.left.clear();
    return hal::ReadStatus::kError;
  }
  return hal::ReadStatus::kOk;
}

KittiLidar::KittiLidar(KittiStream stream, hal::LidarInfo info, SweepModel sweep,
                       std::string ring_time_folder)
    : stream_(std::move(stream)),
      info_(info),
      sweep_(sweep),
      ring_time_folder_(std::move(ring_time_folder)),
      half_sweep_(from_seconds(0.5 * sweep.sweep_duration_s)) {}

std::optional<TimeNs> KittiLidar::next_sample_time() {
  if (next_scan_ >= stream_.times.size()) return std::nullopt;
  return sweep_start(next_scan_);
}

std::optional<TimeNs> KittiLidar::next_available_time() {
  const std::optional<TimeNs> start = next_sample_time();
  if (!start) return std::nullopt;
  return *start + from_seconds(sweep_.sweep_duration_s);
}

hal::ReadStatus KittiLidar::read(hal::LidarScan& out) {
  if (next_scan_ >= stream_.times.size()) return hal::ReadStatus::kEndOfStream;
  const std::size_t scan = next_scan_++;
  out.stamp = sweep_start(scan);
  out.sweep_duration = from_seconds(sweep_.sweep_duration_s);
  out.seq = scan;
  if (!read_kitti_scan(stream_.files[scan], sweep_, out, error_)) return hal::ReadStatus::kError;
  if (ring_time_folder_.empty()) return hal::ReadStatus::kOk;
  const std::string sidecar =
      (std::filesystem::path(ring_time_folder_) / std::filesystem::path(stream_.files[scan]).filename()).string();
  if (read_ring_time_sidecar(sidecar, out, error_)) return hal::ReadStatus::kOk;
  out.clear();  // a scan without its recorded times would be deskewed wrongly: not delivered
  return hal::ReadStatus::kError;
}

std::optional<TimeNs> KittiImu::next_sample_time() {
  if (next_ >= samples_.size()) return std::nullopt;
  return samples_[next_].stamp;
}

hal::ReadStatus KittiImu::read(hal::ImuSample& out) {
  if (next_ >= samples_.size()) return hal::ReadStatus::kEndOfStream;
  out = samples_[next_++];
  return hal::ReadStatus::kOk;
}

std::optional<TimeNs> KittiGroundTruth::next_sample_time() {
  if (next_pose_ >= poses_.size()) return std::nullopt;
  return poses_[next_pose_].stamp;
}

hal::ReadStatus KittiGroundTruth::read(hal::PoseStamped& out) {
  if (next_pose_ >= poses_.size()) return hal::ReadStatus::kEndOfStream;
  out = poses_[next_pose_++];
  return hal::ReadStatus::kOk;
}

std::vector<hal::PoseStamped> deck_poses_from_kitti(const KittiGroundTruthPoses& ground_truth,
                                                    const hal::Pose3& T_body_camera) {
  std::vector<hal::PoseStamped> poses;
  if (ground_truth.T_cam0start_cam0.empty()) return poses;
  const Eigen::Isometry3d T_body_cam = isometry_from_pose(T_body_camera);
  const Eigen::Isometry3d T_cam_body = T_body_cam.inverse();
  const Eigen::Isometry3d T_first_inv =
      isometry_from_kitti(ground_truth.T_cam0start_cam0.front()).inverse();
  poses.reserve(ground_truth.T_cam0start_cam0.size());
  for (std::size_t i = 0; i < ground_truth.T_cam0start_cam0.size(); ++i) {
    const Eigen::Isometry3d T_cam0start_cam0 =
        T_first_inv * isometry_from_kitti(ground_truth.T_cam0start_cam0[i]);
    hal::PoseStamped pose;
    pose.stamp = ground_truth.times[i];
    pose.pose = pose_from_isometry(T_body_cam * T_cam0start_cam0 * T_cam_body);
    poses.push_back(pose);
  }
  return poses;
}

}  // namespace deckloc::sim
