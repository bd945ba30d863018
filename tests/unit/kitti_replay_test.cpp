// Round trip through KittiWriter and KittiReplayBackend: what is written is read back identically
// (images, points, stamps, ground truth in the deck frame), and damaged frames are reported with
// the file while the stream goes on.
#include <gtest/gtest.h>

#include "tests/unit/temp_dir.hpp"
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim_hal/replay/kitti_replay_backend.hpp"
#include "sim_hal/replay/kitti_text.hpp"
#include "sim_hal/replay/kitti_writer.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::sim {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 8, kHeight = 6;
constexpr TimeNs kFirstStamp = 1'000'000'000;
constexpr TimeNs kFramePeriod = 100'000'000;  // 10 Hz
constexpr TimeNs kSweep = 100'000'000;
constexpr std::size_t kScanCapacity = 64;

using deckloc::test::TempDir;

Eigen::Isometry3d make_pose(double yaw, double pitch, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

// A camera mount that is not the identity: optical frame looking forward, pitched and offset.
hal::Pose3 tilted_camera_mount() {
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

hal::StereoFrame make_frame(int i, bool stereo) {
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
hal::LidarScan make_scan(TimeNs mid_sweep, int i) {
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

Recording make_recording(int frame_count, bool stereo = true) {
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

void write_recording(const Recording& r, const std::string& dir,
                     const hal::Pose3& T_body_camera = {}) {
  KittiWriterOptions options;
  options.out_dir = dir;
  options.T_body_camera = T_body_camera;
  KittiWriter writer(options, r.rig);
  for (const hal::StereoFrame& f : r.frames) writer.write_stereo_frame(f);
  for (const hal::LidarScan& s : r.scans) writer.write_lidar_scan(s);
  for (const hal::PoseStamped& p : r.truth) writer.write_ground_truth(p);
  writer.finish();
}

std::unique_ptr<KittiReplayBackend> open_backend(const std::string& dir,
                                                 const hal::Pose3& T_body_camera = {}) {
  KittiReplayOptions options;
  options.sequence_dir = dir;
  options.T_body_camera = T_body_camera;
  return KittiReplayBackend::open(options);
}

// Buffers as the service allocates them at start-up.
hal::StereoFrame frame_buffers(std::size_t pixels = kWidth * kHeight) {
  hal::StereoFrame f;
  f.left = hal::ImageBuffer(pixels);
  f.right = hal::ImageBuffer(pixels);
  return f;
}

hal::LidarScan scan_buffer(std::size_t capacity = kScanCapacity) {
  hal::LidarScan scan;
  scan.reserve(capacity);
  return scan;
}

bool same_pixels(const hal::ImageBuffer& a, const hal::ImageBuffer& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      if (a.row(y)[x] != b.row(y)[x]) return false;
    }
  }
  return true;
}

void expect_pose_near(const hal::Pose3& actual, const Eigen::Isometry3d& expected, double tol) {
  const Eigen::Isometry3d A = isometry_from_pose(actual);
  EXPECT_LT((A.translation() - expected.translation()).norm(), tol);
  EXPECT_LT((A.linear() - expected.linear()).norm(), tol);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(KittiReplay, ReadsBackImagesPointsStampsAndRigAsWritten) {
  TempDir tmp;
  const Recording rec = make_recording(3);
  write_recording(rec, tmp.str());
  // Camera and lidar share their times: one times.txt, no per-sensor files.
  EXPECT_FALSE(fs::exists(tmp / "image_0/times.txt"));
  EXPECT_FALSE(fs::exists(tmp / "velodyne/times.txt"));

  auto backend = open_backend(tmp.str());
  EXPECT_TRUE(backend->notices().empty());
  const hal::RigDescription rig = backend->rig();
  ASSERT_TRUE(rig.camera && rig.lidar && rig.T_camera_lidar);
  EXPECT_EQ(rig.camera->width, kWidth);
  EXPECT_EQ(rig.camera->height, kHeight);
  EXPECT_DOUBLE_EQ(rig.camera->fx, 410.5);
  EXPECT_DOUBLE_EQ(rig.camera->fy, 411.25);
  EXPECT_DOUBLE_EQ(rig.camera->cx, 3.75);
  EXPECT_DOUBLE_EQ(rig.camera->cy, 2.5);
  EXPECT_NEAR(rig.camera->baseline_m, 0.12, 1e-9);
  EXPECT_TRUE(rig.camera->has_right);
  EXPECT_EQ(rig.lidar->beams, 0);
  EXPECT_NEAR(rig.lidar->rate_hz, 10.0, 1e-9);
  EXPECT_TRUE(rig.has_ground_truth);
  EXPECT_FALSE(rig.has_imu);
  expect_pose_near(*rig.T_camera_lidar, isometry_from_pose(*rec.rig.T_camera_lidar), 1e-8);

  hal::StereoCamera* camera = backend->stereo_camera();
  ASSERT_NE(camera, nullptr);
  hal::StereoFrame frame = frame_buffers();
  for (const hal::StereoFrame& expected : rec.frames) {
    ASSERT_EQ(camera->next_sample_time(), expected.stamp);
    ASSERT_EQ(camera->read(frame), hal::ReadStatus::kOk) << camera->error();
    EXPECT_EQ(frame.stamp, expected.stamp);
    EXPECT_EQ(frame.seq, expected.seq);
    EXPECT_TRUE(same_pixels(frame.left, expected.left));
    EXPECT_TRUE(same_pixels(frame.right, expected.right));
  }
  EXPECT_EQ(camera->next_sample_time(), std::nullopt);
  EXPECT_EQ(camera->read(frame), hal::ReadStatus::kEndOfStream);

  hal::Lidar* lidar = backend->lidar();
  ASSERT_NE(lidar, nullptr);
  hal::LidarScan scan = scan_buffer();
  for (const hal::LidarScan& expected : rec.scans) {
    ASSERT_EQ(lidar->next_sample_time(), expected.stamp);
    ASSERT_EQ(lidar->read(scan), hal::ReadStatus::kOk) << lidar->error();
    EXPECT_EQ(scan.stamp, expected.stamp);  // sweep start = mid-sweep time - half a sweep
    EXPECT_EQ(scan.sweep_duration, kSweep);
    ASSERT_EQ(scan.size(), expected.size());
    EXPECT_EQ(scan.capacity(), kScanCapacity);  // filled in place, never reallocated
    for (std::size_t k = 0; k < scan.size(); ++k) {
      EXPECT_EQ(scan[k].x, expected[k].x);
      EXPECT_EQ(scan[k].y, expected[k].y);
      EXPECT_EQ(scan[k].z, expected[k].z);
      EXPECT_EQ(scan[k].intensity, expected[k].intensity);
      EXPECT_EQ(scan[k].ring, hal::kRingUnknown);
    }
    // Clockwise from the rear: left at a quarter sweep, front at half, right at three quarters.
    EXPECT_NEAR(scan[0].time_offset_s, 0.050, 1e-6);
    EXPECT_NEAR(scan[1].time_offset_s, 0.025, 1e-6);
    EXPECT_NEAR(scan[2].time_offset_s, 0.075, 1e-6);
    EXPECT_NEAR(scan[3].time_offset_s, 0.000, 1e-4);
    EXPECT_NEAR(scan[4].time_offset_s, 0.100, 1e-4);
  }
  EXPECT_EQ(lidar->read(scan), hal::ReadStatus::kEndOfStream);
  EXPECT_EQ(backend->imu(), nullptr);
}

TEST(KittiReplay, CounterClockwiseSpinMirrorsTheTimeOffsets) {
  TempDir tmp;
  write_recording(make_recording(1), tmp.str());
  KittiReplayOptions options;
  options.sequence_dir = tmp.str();
  options.lidar_spin = SpinDirection::kCounterClockwise;
  auto backend = KittiReplayBackend::open(options);
  hal::LidarScan scan = scan_buffer();
  ASSERT_EQ(backend->lidar()->read(scan), hal::ReadStatus::kOk);
  EXPECT_NEAR(scan[1].time_offset_s, 0.075, 1e-6);  // left is now three quarters in
  EXPECT_NEAR(scan[2].time_offset_s, 0.025, 1e-6);
}

TEST(KittiReplay, GroundTruthComesBackInTheDeckFrame) {
  const Recording rec = make_recording(4);
  const hal::Pose3 mount = tilted_camera_mount();
  const Eigen::Isometry3d T_body_cam = isometry_from_pose(mount);
  for (const hal::Pose3& T_body_camera : {hal::Pose3{}, mount}) {
    TempDir tmp;
    write_recording(rec, tmp.str(), T_body_camera);
    auto backend = open_backend(tmp.str(), T_body_camera);
    hal::GroundTruth* truth = backend->ground_truth();
    ASSERT_NE(truth, nullptr);
    hal::PoseStamped pose;
    for (const hal::PoseStamped& expected : rec.truth) {
      ASSERT_EQ(truth->next_sample_time(), expected.stamp);
      ASSERT_EQ(truth->read(pose), hal::ReadStatus::kOk);
      EXPECT_EQ(pose.stamp, expected.stamp);
      expect_pose_near(pose.pose, isometry_from_pose(expected.pose), 1e-7);
    }
    EXPECT_EQ(truth->read(pose), hal::ReadStatus::kEndOfStream);
  }

  // The poses file holds cam0 motion, T_cam0start_cam0 = T_body_cam^-1 T_deck_body T_body_cam,
  // and a replay with an identity mount reports exactly that as the body pose.
  TempDir tmp;
  write_recording(rec, tmp.str(), mount);
  const std::vector<KittiMatrix3x4> poses = read_kitti_poses_file((tmp / "poses/00.txt").string());
  ASSERT_EQ(poses.size(), rec.truth.size());
  auto backend = open_backend(tmp.str());
  hal::PoseStamped pose;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Isometry3d expected =
        T_body_cam.inverse() * isometry_from_pose(rec.truth[i].pose) * T_body_cam;
    EXPECT_LT((isometry_from_kitti(poses[i]).matrix() - expected.matrix()).norm(), 1e-7);
    ASSERT_EQ(backend->ground_truth()->read(pose), hal::ReadStatus::kOk);
    expect_pose_near(pose.pose, expected, 1e-7);
  }
}

TEST(KittiReplay, WriterAlsoWritesTumGroundTruth) {
  TempDir tmp;
  const Recording rec = make_recording(2);
  write_recording(rec, tmp.str());
  std::ifstream tum(tmp / "groundtruth.tum");
  double t, tx, ty, tz, qx, qy, qz, qw;
  tum >> t >> tx >> ty >> tz >> qx >> qy >> qz >> qw;  // line 0: identity
  EXPECT_DOUBLE_EQ(t, 1.0);
  EXPECT_DOUBLE_EQ(qw, 1.0);
  tum >> t >> tx >> ty >> tz >> qx >> qy >> qz >> qw;
  EXPECT_DOUBLE_EQ(t, 1.1);
  EXPECT_NEAR(tx, rec.truth[1].pose.translation[0], 1e-9);
  EXPECT_NEAR(qz, rec.truth[1].pose.quaternion_xyzw[2], 1e-9);
}

TEST(KittiReplay, TruncatedScanIsAnErrorNamingFileAndSizeAndTheStreamGoesOn) {
  TempDir tmp;
  write_recording(make_recording(3), tmp.str());
  const fs::path bin = tmp / "velodyne/000001.bin";
  fs::resize_file(bin, fs::file_size(bin) - 3);
  auto backend = open_backend(tmp.str());
  hal::LidarScan scan = scan_buffer();
  EXPECT_EQ(backend->lidar()->read(scan), hal::ReadStatus::kOk);
  EXPECT_EQ(backend->lidar()->read(scan), hal::ReadStatus::kError);
  EXPECT_TRUE(contains(backend->lidar()->error(), bin.string())) << backend->lidar()->error();
  EXPECT_TRUE(contains(backend->lidar()->error(), "77 bytes")) << backend->lidar()->error();
  EXPECT_EQ(scan.size(), 0u);
  EXPECT_EQ(backend->lidar()->read(scan), hal::ReadStatus::kOk);
  EXPECT_EQ(scan.seq, 2u);
}

TEST(KittiReplay, ScanLargerThanCapacityIsRefused) {
  TempDir tmp;
  write_recording(make_recording(1), tmp.str());
  auto backend = open_backend(tmp.str());
  hal::LidarScan scan = scan_buffer(3);
  ASSERT_EQ(backend->lidar()->read(scan), hal::ReadStatus::kError);
  const std::string& error = backend->lidar()->error();
  EXPECT_TRUE(contains(error, "000000.bin")) << error;
  EXPECT_TRUE(contains(error, "5 points")) << error;
  EXPECT_TRUE(contains(error, "capacity of 3")) << error;
  EXPECT_EQ(scan.capacity(), 3u);
}

TEST(KittiReplay, MissingOrCorruptPngIsAnErrorNamingTheFile) {
  TempDir tmp;
  write_recording(make_recording(4), tmp.str());
  auto backend = open_backend(tmp.str());
  // Damaged after open: one file gone, one overwritten with garbage.
  fs::remove(tmp / "image_0/000001.png");
  std::ofstream(tmp / "image_1/000002.png") << "not a png";
  hal::StereoCamera* camera = backend->stereo_camera();
  hal::StereoFrame frame = frame_buffers();
  EXPECT_EQ(camera->read(frame), hal::ReadStatus::kOk);
  EXPECT_EQ(camera->read(frame), hal::ReadStatus::kError);
  EXPECT_TRUE(contains(camera->error(), (tmp / "image_0/000001.png").string())) << camera->error();
  EXPECT_TRUE(contains(camera->error(), "does not exist")) << camera->error();
  EXPECT_EQ(camera->read(frame), hal::ReadStatus::kError);
  EXPECT_TRUE(contains(camera->error(), (tmp / "image_1/000002.png").string())) << camera->error();
  EXPECT_EQ(camera->read(frame), hal::ReadStatus::kOk);
  EXPECT_EQ(frame.seq, 3u);
}

TEST(KittiReplay, ImageLargerThanBufferIsRefused) {
  TempDir tmp;
  write_recording(make_recording(1), tmp.str());
  auto backend = open_backend(tmp.str());
  hal::StereoFrame frame = frame_buffers(kWidth * kHeight - 1);
  ASSERT_EQ(backend->stereo_camera()->read(frame), hal::ReadStatus::kError);
  const std::string& error = backend->stereo_camera()->error();
  EXPECT_TRUE(contains(error, "image_0/000000.png")) << error;
  EXPECT_TRUE(contains(error, "8x6 (48 px)")) << error;
  EXPECT_TRUE(contains(error, "capacity of 47 px")) << error;
  EXPECT_TRUE(frame.left.empty());
}

TEST(KittiReplay, OpenErrorsNameTheFile) {
  TempDir tmp;
  write_recording(make_recording(3), tmp.str());
  std::ofstream(tmp / "times.txt", std::ios::app) << "9.0\n";
  try {
    open_backend(tmp.str());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), (tmp / "times.txt").string())) << e.what();
    EXPECT_TRUE(contains(e.what(), "4 timestamp lines")) << e.what();
    EXPECT_TRUE(contains(e.what(), "3 .png files")) << e.what();
  }
  fs::remove(tmp / "calib.txt");
  try {
    open_backend(tmp.str());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), "calib.txt")) << e.what();
  }
}

TEST(KittiReplay, StereoOnlySequenceRunsWithTheCamera) {
  TempDir tmp;
  write_recording(make_recording(2), tmp.str());
  fs::remove_all(tmp / "velodyne");
  auto backend = open_backend(tmp.str());
  EXPECT_EQ(backend->lidar(), nullptr);
  EXPECT_FALSE(backend->rig().lidar.has_value());
  ASSERT_EQ(backend->notices().size(), 1u);
  EXPECT_TRUE(contains(backend->notices()[0], "velodyne")) << backend->notices()[0];
  hal::StereoFrame frame = frame_buffers();
  EXPECT_EQ(backend->stereo_camera()->read(frame), hal::ReadStatus::kOk);
  EXPECT_FALSE(frame.right.empty());
}

TEST(KittiReplay, LidarOnlySequenceRunsWithTheLidar) {
  TempDir tmp;
  write_recording(make_recording(2), tmp.str());
  fs::remove_all(tmp / "image_0");
  fs::remove_all(tmp / "image_1");
  auto backend = open_backend(tmp.str());
  EXPECT_EQ(backend->stereo_camera(), nullptr);
  EXPECT_FALSE(backend->rig().camera.has_value());
  EXPECT_TRUE(backend->rig().has_ground_truth);  // poses align with times.txt
  hal::LidarScan scan = scan_buffer();
  EXPECT_EQ(backend->lidar()->read(scan), hal::ReadStatus::kOk);
  EXPECT_EQ(scan.size(), 5u);
}

TEST(KittiReplay, OneCameraAndLidarRunsMono) {
  TempDir tmp;
  write_recording(make_recording(2, /*stereo=*/false), tmp.str());
  EXPECT_FALSE(fs::exists(tmp / "image_1"));
  auto backend = open_backend(tmp.str());
  ASSERT_TRUE(backend->rig().camera.has_value());
  EXPECT_FALSE(backend->rig().camera->has_right);
  EXPECT_EQ(backend->rig().camera->baseline_m, 0.0);
  hal::StereoFrame frame = frame_buffers();
  ASSERT_EQ(backend->stereo_camera()->read(frame), hal::ReadStatus::kOk);
  EXPECT_TRUE(frame.right.empty());
  EXPECT_NE(backend->lidar(), nullptr);
}

TEST(KittiReplay, DisabledSensorIsNotReplayed) {
  TempDir tmp;
  write_recording(make_recording(2), tmp.str());
  KittiReplayOptions options;
  options.sequence_dir = tmp.str();
  options.use_lidar = false;
  auto backend = KittiReplayBackend::open(options);
  EXPECT_EQ(backend->lidar(), nullptr);
  EXPECT_NE(backend->stereo_camera(), nullptr);
}

TEST(KittiReplay, SensorsAtDifferentRatesKeepTheirOwnTimes) {
  TempDir tmp;
  Recording rec = make_recording(2);
  rec.scans.clear();
  for (int i = 0; i < 4; ++i) rec.scans.push_back(make_scan(kFirstStamp + i * kFramePeriod / 2, i));
  write_recording(rec, tmp.str());
  ASSERT_TRUE(fs::exists(tmp / "image_0/times.txt"));
  ASSERT_TRUE(fs::exists(tmp / "velodyne/times.txt"));

  auto backend = open_backend(tmp.str());
  EXPECT_NEAR(backend->rig().lidar->rate_hz, 20.0, 1e-9);
  std::vector<TimeNs> camera_stamps, lidar_stamps;
  hal::StereoFrame frame = frame_buffers();
  hal::LidarScan scan = scan_buffer();
  while (backend->stereo_camera()->read(frame) == hal::ReadStatus::kOk)
    camera_stamps.push_back(frame.stamp);
  while (backend->lidar()->read(scan) == hal::ReadStatus::kOk) lidar_stamps.push_back(scan.stamp);
  EXPECT_EQ(camera_stamps, (std::vector<TimeNs>{rec.frames[0].stamp, rec.frames[1].stamp}));
  ASSERT_EQ(lidar_stamps.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(lidar_stamps[i], rec.scans[i].stamp);
}

TEST(KittiReplay, WriterInterpolatesGroundTruthAtImageTimes) {
  TempDir tmp;
  Recording rec = make_recording(2);
  // Truth at 20 Hz, straight-line motion: the image time between two samples gets their mean.
  rec.truth.clear();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Isometry3d T = make_pose(0.1 * i, 0.0, {1.0 * i, 0.0, 0.0});
    rec.truth.push_back({kFirstStamp + i * kFramePeriod / 2, pose_from_isometry(T)});
  }
  rec.frames[1].stamp = kFirstStamp + kFramePeriod / 4 * 3;  // between truth samples 1 and 2
  write_recording(rec, tmp.str());
  auto backend = open_backend(tmp.str());
  hal::PoseStamped pose;
  ASSERT_EQ(backend->ground_truth()->read(pose), hal::ReadStatus::kOk);
  ASSERT_EQ(backend->ground_truth()->read(pose), hal::ReadStatus::kOk);
  EXPECT_EQ(pose.stamp, rec.frames[1].stamp);
  expect_pose_near(pose.pose, make_pose(0.15, 0.0, {1.5, 0.0, 0.0}), 1e-7);
}

TEST(KittiReplay, WriterRefusesOutOfOrderStampsAndMissingCamera) {
  TempDir tmp;
  const Recording rec = make_recording(2);
  KittiWriterOptions options;
  options.out_dir = tmp.str();
  KittiWriter writer(options, rec.rig);
  writer.write_stereo_frame(rec.frames[1]);
  EXPECT_THROW(writer.write_stereo_frame(rec.frames[0]), std::runtime_error);
  hal::RigDescription no_camera;
  try {
    KittiWriter bad(options, no_camera);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), "calib.txt")) << e.what();
  }
}

}  // namespace
}  // namespace deckloc::sim
