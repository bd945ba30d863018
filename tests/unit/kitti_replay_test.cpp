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
    ASSERT_EQ(lidar->next_available_time(), expected.stamp + kSweep);  // complete at sweep end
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
  write_recording(rec, tmp.str(), {}, Layout::kWithDecklocExtras);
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

namespace deckloc::sim {
namespace {

using namespace kitti_test;

// A deckloc recording keeps what KITTI drops: each point's ring and time offset, the IMU, and the
// deck-frame ground truth at its own rate; the replay returns them exactly.
TEST(KittiReplay, DecklocExtrasComeBackExactly) {
  TempDir tmp;
  Recording rec = make_recording(3);
  for (hal::LidarScan& scan : rec.scans) {
    for (std::size_t k = 0; k < scan.size(); ++k) {
      scan[k].ring = static_cast<std::uint16_t>(k * 7);
      scan[k].time_offset_s = 0.0123f * static_cast<float>(k);  // not what the azimuth says
    }
  }
  KittiWriterOptions options;
  options.out_dir = tmp.str();
  {
    KittiWriter writer(options, rec.rig);
    for (const hal::StereoFrame& f : rec.frames) writer.write_stereo_frame(f);
    for (const hal::LidarScan& s : rec.scans) writer.write_lidar_scan(s);
    for (int i = 0; i < 7; ++i) {  // between the images, at their own times
      hal::PoseStamped p = rec.truth[0];
      p.stamp = kFirstStamp + i * kFramePeriod / 3;
      p.pose.translation = {0.1 * i + 1e-13, -2.0 / 3.0, 1.0 / 7.0};
      writer.write_ground_truth(p);
    }
    for (int i = 0; i < 4; ++i) {
      hal::ImuSample imu;
      imu.stamp = kFirstStamp + i * 10'000'000;
      imu.specific_force = {0.1 / 3.0, -9.81 + 1e-12 * i, 2.0 / 7.0};
      imu.angular_rate = {1e-5 * i, -1.0 / 3.0, 0.0};
      writer.write_imu_sample(imu);
    }
    writer.finish();
  }
  KittiReplayOptions replay;
  replay.sequence_dir = tmp.str();
  replay.lidar_beams = 32;
  auto backend = KittiReplayBackend::open(replay);
  EXPECT_EQ(backend->rig().lidar->beams, 32);
  hal::LidarScan scan = scan_buffer();
  for (const hal::LidarScan& expected : rec.scans) {
    ASSERT_EQ(backend->lidar()->read(scan), hal::ReadStatus::kOk) << backend->lidar()->error();
    ASSERT_EQ(scan.size(), expected.size());
    for (std::size_t k = 0; k < scan.size(); ++k) {
      EXPECT_EQ(scan[k].ring, expected[k].ring);
      EXPECT_EQ(scan[k].time_offset_s, expected[k].time_offset_s);
    }
  }
  ASSERT_NE(backend->ground_truth(), nullptr);
  hal::PoseStamped pose;
  for (int i = 0; i < 7; ++i) {
    ASSERT_EQ(backend->ground_truth()->read(pose), hal::ReadStatus::kOk);
    EXPECT_EQ(pose.stamp, kFirstStamp + i * kFramePeriod / 3);
    EXPECT_EQ(pose.pose.translation[0], 0.1 * i + 1e-13);  // exact, not to 10 digits
    EXPECT_EQ(pose.pose.translation[1], -2.0 / 3.0);
  }
  EXPECT_EQ(backend->ground_truth()->read(pose), hal::ReadStatus::kEndOfStream);
  ASSERT_NE(backend->imu(), nullptr);
  hal::ImuSample imu;
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(backend->imu()->read(imu), hal::ReadStatus::kOk);
    EXPECT_EQ(imu.stamp, kFirstStamp + i * 10'000'000);
    EXPECT_EQ(imu.specific_force[1], -9.81 + 1e-12 * i);
    EXPECT_EQ(imu.angular_rate[1], -1.0 / 3.0);
  }
  EXPECT_EQ(backend->imu()->read(imu), hal::ReadStatus::kEndOfStream);
}

TEST(KittiReplay, ATruncatedRingTimeFileIsAnErrorNamingIt) {
  TempDir tmp;
  write_recording(make_recording(2), tmp.str(), {}, Layout::kWithDecklocExtras);
  const auto sidecar = tmp / "velodyne_ring_time/000001.bin";
  std::filesystem::resize_file(sidecar, std::filesystem::file_size(sidecar) - 3);
  auto backend = open_backend(tmp.str());
  hal::LidarScan scan = scan_buffer();
  EXPECT_EQ(backend->lidar()->read(scan), hal::ReadStatus::kOk);
  EXPECT_EQ(backend->lidar()->read(scan), hal::ReadStatus::kError);
  EXPECT_TRUE(contains(backend->lidar()->error(), "velodyne_ring_time/000001.bin"))
      << backend->lidar()->error();
  EXPECT_EQ(scan.size(), 0u);  // a scan without its recorded times is not delivered
}

TEST(KittiReplay, AMalformedImuFileIsRefusedAtOpenNamingTheLine) {
  TempDir tmp;
  write_recording(make_recording(2), tmp.str());
  {
    std::ofstream imu(tmp / "imu.csv");
    imu << "t_s,fx,fy,fz,wx,wy,wz\n1.0,0,0,9.8,0,0,0\n1.01,0,0,nan,0,0,0\n";
  }
  try {
    open_backend(tmp.str());
    FAIL() << "expected the malformed imu.csv to be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), "imu.csv:3:")) << e.what();
  }
}

}  // namespace
}  // namespace deckloc::sim
