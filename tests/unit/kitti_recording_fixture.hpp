#pragma once
// Shared by the KITTI replay tests: a small recording with distinct values in every field, the
// buffers the service would allocate, and comparisons.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim_hal/replay/kitti_replay_backend.hpp"
#include "sim_hal/replay/kitti_layout.hpp"
#include "sim_hal/replay/kitti_text.hpp"
#include "sim_hal/replay/kitti_writer.hpp"
#include "sim_hal/replay/pose_conversions.hpp"
#include "tests/unit/temp_dir.hpp"

namespace deckloc::sim::kitti_test {

namespace fs = std::filesystem;

inline constexpr int kWidth = 8, kHeight = 6;
inline constexpr TimeNs kFirstStamp = 1'000'000'000;
inline constexpr TimeNs kFramePeriod = 100'000'000;  // 10 Hz
inline constexpr TimeNs kSweep = 100'000'000;
inline constexpr std::size_t kScanCapacity = 64;

using deckloc::test::TempDir;

inline Eigen::Isometry3d make_pose(double yaw, double pitch, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

// A camera mount that is not the identity: optical frame looking forward, pitched and offset.
inline hal::Pose3 tilted_camera_mount() {
  Eigen::Matrix3d optical_to_body;
  optical_to_body << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix() * optical_to_body;
  T.translation() = Eigen::Vector3d(1.2, -0.3, 1.5);
  return pose_from_isometry(T);
}

// Everything a small recording holds, generated so each value is distinct.
struct Recording {
  hal::RigDescription rig;
  std::vector<hal::StereoFrame> frames;
  std::vector<hal::LidarScan> scans;
  std::vector<hal::PoseStamped> truth;  // T_deck_body, first pose identity
};

inline hal::StereoFrame make_frame(int i, bool stereo) {
  hal::StereoFrame f;
  f.stamp = kFirstStamp + i * kFramePeriod;
  f.seq = static_cast<std::uint64_t>(i);
  f.left = hal::ImageBuffer(kWidth * kHeight);
  f.left.resize(kWidth, kHeight);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x)
      f.left.row(y)[x] = static_cast<std::uint8_t>(31 * x + 17 * y + 7 * i);
  }
  if (stereo) {
    f.right = hal::ImageBuffer(kWidth * kHeight);
    f.right.resize(kWidth, kHeight);
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x)
        f.right.row(y)[x] = static_cast<std::uint8_t>(255 - 13 * x - y - i);
    }
  }
  return f;
}

// Points at known azimuths: front, left, right, just left of the rear, just right of the rear.
inline hal::LidarScan make_scan(TimeNs mid_sweep, int i) {
  hal::LidarScan scan;
  scan.reserve(kScanCapacity);
  scan.stamp = mid_sweep - kSweep / 2;
  scan.sweep_duration = kSweep;
  const float s = 1.0f + 0.1f * static_cast<float>(i);
  const float xy[5][2] = {{10, 0}, {0, 5}, {0, -5}, {-8, 1e-3f}, {-8, -1e-3f}};
  for (int k = 0; k < 5; ++k) {
    hal::LidarPoint p;
    p.x = s * xy[k][0];
    p.y = s * xy[k][1];
    p.z = -1.5f + 0.25f * static_cast<float>(k);
    p.intensity = 0.1f * static_cast<float>(k + 1);
    scan.push_back(p);
  }
  return scan;
}

inline Recording make_recording(int frame_count, bool stereo = true) {
  Recording r;
  hal::CameraInfo camera;
  camera.width = kWidth;
  camera.height = kHeight;
  camera.fx = 410.5;
  camera.fy = 411.25;
  camera.cx = 3.75;
  camera.cy = 2.5;
  camera.baseline_m = stereo ? 0.12 : 0.0;
  camera.has_right = stereo;
  r.rig.camera = camera;
  r.rig.T_camera_lidar = pose_from_isometry(make_pose(0.02, -0.01, {0.1, -0.2, 0.3}));
  for (int i = 0; i < frame_count; ++i) {
    r.frames.push_back(make_frame(i, stereo));
    r.scans.push_back(make_scan(r.frames.back().stamp, i));
    const Eigen::Isometry3d T_deck_body =
        make_pose(0.05 * i, 0.01 * i, {1.5 * i, 0.2 * i * i, 0.01 * i});
    r.truth.push_back({r.frames.back().stamp, pose_from_isometry(T_deck_body)});
  }
  return r;
}

// What a recording holds: the KITTI layout alone, as any KITTI sequence, or with deckloc's
// additions (velodyne_ring_time/, groundtruth.tum) as `deckloc record` writes it.
enum class Layout { kPlainKitti, kWithDecklocExtras };

inline void write_recording(const Recording& r, const std::string& dir,
                            const hal::Pose3& T_body_camera = {},
                            Layout layout = Layout::kPlainKitti) {
  KittiWriterOptions options;
  options.out_dir = dir;
  options.T_body_camera = T_body_camera;
  KittiWriter writer(options, r.rig);
  for (const hal::StereoFrame& f : r.frames) writer.write_stereo_frame(f);
  for (const hal::LidarScan& s : r.scans) writer.write_lidar_scan(s);
  for (const hal::PoseStamped& p : r.truth) writer.write_ground_truth(p);
  writer.finish();
  if (layout == Layout::kPlainKitti) {
    std::filesystem::remove_all(std::filesystem::path(dir) / kitti_layout::kRingTimeFolder);
    std::filesystem::remove(std::filesystem::path(dir) / kitti_layout::kDeckGroundTruthFile);
  }
}

inline std::unique_ptr<KittiReplayBackend> open_backend(const std::string& dir,
                                                 const hal::Pose3& T_body_camera = {}) {
  KittiReplayOptions options;
  options.sequence_dir = dir;
  options.T_body_camera = T_body_camera;
  return KittiReplayBackend::open(options);
}

// Buffers as the service allocates them at start-up.
inline hal::StereoFrame frame_buffers(std::size_t pixels = kWidth * kHeight) {
  hal::StereoFrame f;
  f.left = hal::ImageBuffer(pixels);
  f.right = hal::ImageBuffer(pixels);
  return f;
}

inline hal::LidarScan scan_buffer(std::size_t capacity = kScanCapacity) {
  hal::LidarScan scan;
  scan.reserve(capacity);
  return scan;
}

inline bool same_pixels(const hal::ImageBuffer& a, const hal::ImageBuffer& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      if (a.row(y)[x] != b.row(y)[x]) return false;
    }
  }
  return true;
}

inline void expect_pose_near(const hal::Pose3& actual, const Eigen::Isometry3d& expected, double tol) {
  const Eigen::Isometry3d A = isometry_from_pose(actual);
  EXPECT_LT((A.translation() - expected.translation()).norm(), tol);
  EXPECT_LT((A.linear() - expected.linear()).norm(), tol);
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}


}  // namespace deckloc::sim::kitti_test
