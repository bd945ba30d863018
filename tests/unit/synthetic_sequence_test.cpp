// The synthetic sequence: deterministic for a seed, readable by the KITTI replay, and physically
// consistent (lidar ground returns on the plane, lidar timing as the replay reconstructs it).
#include "sim_hal/synthetic/synthetic_sequence.hpp"

#include <gtest/gtest.h>

#include "tests/unit/temp_dir.hpp"
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "sim_hal/replay/kitti_replay_backend.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::sim {
namespace {

namespace fs = std::filesystem;

using deckloc::test::TempDir;

// Small and quick, but the real camera model, lidar and scene.
SyntheticSequenceOptions small_options(std::uint64_t seed) {
  SyntheticSequenceOptions options;
  options.frame_count = 3;
  options.seed = seed;
  options.camera.width = 320;
  options.camera.height = 240;
  return options;
}

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> relative_files(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(fs::relative(entry.path(), dir).string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::unique_ptr<KittiReplayBackend> open_synthetic(const std::string& dir,
                                                   const SyntheticSequenceOptions& options) {
  KittiReplayOptions replay;
  replay.sequence_dir = dir;
  replay.T_body_camera = pose_from_isometry(synthetic_rig(options).T_body_camera);
  replay.lidar_sweep_duration_s = options.lidar.model.sweep_duration_s;
  return KittiReplayBackend::open(replay);
}

TEST(SyntheticSequence, SameSeedGivesIdenticalFilesAndAnotherSeedDiffers) {
  TempDir a, b, c;
  write_synthetic_sequence(small_options(7), a.str());
  write_synthetic_sequence(small_options(7), b.str());
  write_synthetic_sequence(small_options(8), c.str());
  const std::vector<std::string> files = relative_files(fs::path(a.str()));
  ASSERT_EQ(files, relative_files(fs::path(b.str())));
  for (const std::string& f : files) {
    EXPECT_TRUE(file_bytes(a / f) == file_bytes(b / f)) << f;
  }
  // (Compared as booleans: gtest would print the files' bytes.)
  EXPECT_TRUE(file_bytes(a / "image_0/000000.png") != file_bytes(c / "image_0/000000.png"));
  EXPECT_TRUE(file_bytes(a / "velodyne/000000.bin") != file_bytes(c / "velodyne/000000.bin"));
}

TEST(SyntheticSequence, ReadsBackThroughTheKittiReplay) {
  TempDir tmp;
  const SyntheticSequenceOptions options = small_options(3);
  write_synthetic_sequence(options, tmp.str());
  // One clock for both sensors: the camera fires when the lidar faces forward.
  EXPECT_FALSE(fs::exists(tmp / "velodyne/times.txt"));

  auto backend = open_synthetic(tmp.str(), options);
  const SyntheticRig rig = synthetic_rig(options);
  const hal::RigDescription described = backend->rig();
  ASSERT_TRUE(described.camera && described.lidar && described.T_camera_lidar);
  EXPECT_EQ(described.camera->width, 320);
  EXPECT_EQ(described.camera->height, 240);
  EXPECT_DOUBLE_EQ(described.camera->fx, 500.0);
  EXPECT_DOUBLE_EQ(described.camera->cx, 160.0);
  EXPECT_NEAR(described.camera->baseline_m, 0.12, 1e-9);
  EXPECT_NEAR(described.lidar->rate_hz, 10.0, 1e-9);
  const Eigen::Isometry3d T_camera_lidar = isometry_from_pose(*described.T_camera_lidar);
  EXPECT_LT((T_camera_lidar.matrix() - rig.T_camera_lidar().matrix()).norm(), 1e-8);

  hal::StereoFrame frame;
  frame.left = hal::ImageBuffer(320 * 240);
  frame.right = hal::ImageBuffer(320 * 240);
  hal::LidarScan scan;
  scan.reserve(options.lidar.model.max_points());
  hal::PoseStamped truth;
  const SyntheticTrajectory trajectory(options.trajectory);
  for (int i = 0; i < options.frame_count; ++i) {
    ASSERT_EQ(backend->stereo_camera()->read(frame), hal::ReadStatus::kOk);
    EXPECT_EQ(frame.stamp, i * 100'000'000LL);
    EXPECT_FALSE(frame.right.empty());
    ASSERT_EQ(backend->lidar()->read(scan), hal::ReadStatus::kOk);
    EXPECT_EQ(scan.stamp, i * 100'000'000LL - 50'000'000LL);
    EXPECT_GT(scan.size(), 1000u);
    ASSERT_EQ(backend->ground_truth()->read(truth), hal::ReadStatus::kOk);
    const Eigen::Isometry3d expected = trajectory.T_world_body(to_seconds(frame.stamp));
    EXPECT_LT((isometry_from_pose(truth.pose).matrix() - expected.matrix()).norm(), 1e-7);
  }
  EXPECT_EQ(backend->stereo_camera()->read(frame), hal::ReadStatus::kEndOfStream);
}

TEST(SyntheticSequence, ImagesShowTexturedGroundBelowAndSkyAbove) {
  const SyntheticSequenceOptions options = small_options(1);
  const SyntheticRig rig = synthetic_rig(options);
  const SyntheticScene scene = synthetic_scene(options);
  hal::ImageBuffer image(320 * 240);
  RenderOptions render = options.camera.render;
  render.noise_std_gray = 0.0;
  render_gray_image(scene, rig.camera, rig.T_body_camera, render, 1, image);
  EXPECT_EQ(image.row(0)[0], static_cast<std::uint8_t>(render.sky_gray));
  // The near ground (bottom rows) carries texture a feature tracker can use.
  double sum = 0.0, sum_sq = 0.0;
  const int rows = 40;
  for (int y = 240 - rows; y < 240; ++y) {
    for (int x = 0; x < 320; ++x) {
      sum += image.row(y)[x];
      sum_sq += image.row(y)[x] * image.row(y)[x];
    }
  }
  const double n = rows * 320.0;
  EXPECT_GT(std::sqrt(sum_sq / n - (sum / n) * (sum / n)), 10.0);
}

// Is (x, y) within `margin` of a box footprint? (Bounding-circle test: conservative.)
bool near_a_box(const SyntheticScene& scene, const Eigen::Vector2d& xy, double margin) {
  for (const BoxObstacle& box : scene.boxes()) {
    if ((xy - box.center_xy).norm() < 0.5 * box.size.head<2>().norm() + margin) return true;
  }
  return false;
}

TEST(SyntheticLidar, GroundReturnsLieOnThePlaneWithinTheRangeNoise) {
  TempDir tmp;
  const SyntheticSequenceOptions options = small_options(5);
  write_synthetic_sequence(options, tmp.str());
  auto backend = open_synthetic(tmp.str(), options);
  const SyntheticRig rig = synthetic_rig(options);
  const SyntheticScene scene = synthetic_scene(options);
  const SyntheticTrajectory trajectory(options.trajectory);
  hal::LidarScan scan;
  scan.reserve(options.lidar.model.max_points());
  ASSERT_EQ(backend->lidar()->read(scan), hal::ReadStatus::kOk);

  // The vehicle is level on the plane, so a ground point's height is z + mount height whatever
  // the motion during the sweep. Its position in the plane moves by at most half a sweep of
  // travel (7.5 cm) when placed with the mid-sweep pose; boxes are excluded with room to spare.
  const Eigen::Isometry3d T_world_lidar = trajectory.T_world_body(0.0) * rig.T_body_lidar;
  const double noise = options.lidar.model.range_noise_std_m;
  int ground_points = 0;
  for (const hal::LidarPoint& p : scan) {
    const Eigen::Vector3d world = T_world_lidar * Eigen::Vector3d(p.x, p.y, p.z);
    if (near_a_box(scene, world.head<2>(), 0.5)) continue;
    EXPECT_NEAR(world.z(), SyntheticScene::kGroundHeightM, 5.0 * noise) << p.x << " " << p.y;
    EXPECT_GE(p.intensity, 0.0f);
    EXPECT_LE(p.intensity, 1.0f);
    ++ground_points;
  }
  EXPECT_GT(ground_points, 1000);
}

TEST(SyntheticLidar, ReplayRecoversTheCastPointTimes) {
  const SyntheticSequenceOptions options = small_options(2);
  const SyntheticRig rig = synthetic_rig(options);
  const SyntheticScene scene = synthetic_scene(options);
  const SyntheticTrajectory trajectory(options.trajectory);
  hal::LidarScan cast;
  cast.reserve(options.lidar.model.max_points());
  SplitMix64 rng(1);
  cast_lidar_sweep(scene, options.lidar.model, trajectory, rig.T_body_lidar, 0.0, rng, cast);
  SweepModel sweep;
  sweep.sweep_duration_s = options.lidar.model.sweep_duration_s;
  ASSERT_GT(cast.size(), 0u);
  for (const hal::LidarPoint& p : cast) {
    const double replayed =
        sweep_fraction_at_azimuth(p.x, p.y, sweep.direction) * sweep.sweep_duration_s;
    EXPECT_NEAR(replayed, p.time_offset_s, 1e-6);
    EXPECT_LT(p.ring, options.lidar.model.beams);
  }
}

TEST(SyntheticTexture, DetailFinerThanTheFootprintIsFilteredToTheMean) {
  const TextureOptions options;
  const ProceduralTexture texture(options, 42);
  // A footprint far larger than every feature leaves the mean albedo, with the stripes' share.
  const double stripe_share = 1.0 - (1.0 - options.stripe_width_m / options.stripe_period_u_m) *
                                        (1.0 - options.stripe_width_m / options.stripe_period_v_m);
  const double expected =
      options.mean_albedo + stripe_share * (options.stripe_albedo - options.mean_albedo);
  for (const double u : {0.37, 13.1, -52.9}) {
    EXPECT_NEAR(texture.albedo(u, 2.0 * u, TextureFootprint::round(1000.0)), expected, 1e-3);
  }
  // And the variance falls as the footprint grows: no detail survives that cannot be resolved.
  auto variance = [&](double footprint) {
    double sum = 0.0, sum_sq = 0.0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
      const double a =
          texture.albedo(0.731 * i + 0.5, 0.377 * i + 1.5, TextureFootprint::round(footprint));
      sum += a;
      sum_sq += a * a;
    }
    return sum_sq / n - (sum / n) * (sum / n);
  };
  EXPECT_GT(variance(0.01), variance(0.5));
  EXPECT_GT(variance(0.5), variance(5.0));
}

}  // namespace
}  // namespace deckloc::sim
