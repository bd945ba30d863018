// Round trip through KittiWriter and KittiReplayBackend: what is written is read back identically
// (images, points, stamps, ground truth in the deck frame), and damaged frames are reported with
// the file while the stream goes on.
#include <gtest/gtest.h>

#include "tests/unit/kitti_recording_fixture.hpp"

namespace deckloc::sim {
namespace {

using namespace kitti_test;
namespace fs = std::filesystem;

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

}  // namespace
}  // namespace deckloc::sim
