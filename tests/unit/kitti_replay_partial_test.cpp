// KITTI replay of damaged and partial sequences: every damaged frame is reported with its file
// while the stream goes on, and a sequence with only some sensors runs with those.
#include <gtest/gtest.h>

#include "tests/unit/kitti_recording_fixture.hpp"

namespace deckloc::sim {
namespace {

using namespace kitti_test;
namespace fs = std::filesystem;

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
