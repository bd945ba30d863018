// The stereo renderer against the analytic FlatDeckWorld: geometry to the pixel, determinism,
// lighting conditions, and a realism check with an independent tool (OpenCV ORB).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "sim_hal/sensors/stereo_renderer.hpp"
#include "sim_hal/sensors/test_support/flat_deck_world.hpp"

namespace deckloc::sim {
namespace {

using testing::FlatDeckWorld;

// Optical frame looking straight down from `height` m; image up = bow, image right = starboard.
Eigen::Isometry3d camera_looking_down(const Eigen::Vector3d& position_D) {
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();  // x right
  R.col(1) = -Eigen::Vector3d::UnitX();  // y down the image
  R.col(2) = -Eigen::Vector3d::UnitZ();  // z forward
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = position_D;
  return T;
}

// Optical frame looking toward the bow, pitched down by pitch_down_rad.
Eigen::Isometry3d camera_looking_forward(const Eigen::Vector3d& position_D, double pitch_down_rad) {
  Eigen::Matrix3d R;
  R.col(2) = Eigen::Vector3d(std::cos(pitch_down_rad), 0.0, -std::sin(pitch_down_rad));
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = R.col(2).cross(R.col(0));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = position_D;
  return T;
}

StereoCameraModel small_camera() {  // a quarter-size sensor, same optics scaled: fast tests
  StereoCameraModel camera;
  camera.width_px = 640;
  camera.height_px = 360;
  camera.cx_px = 320.0;
  camera.cy_px = 180.0;
  camera.pixel_pitch_um *= 3.0;
  return camera;
}

struct Pair {
  hal::ImageBuffer left, right;
  explicit Pair(const StereoCameraModel& c)
      : left(static_cast<std::size_t>(c.width_px) * c.height_px),
        right(static_cast<std::size_t>(c.width_px) * c.height_px) {}
};

cv::Mat as_mat(hal::ImageBuffer& image) {
  return cv::Mat(image.height(), image.width(), CV_8UC1, image.data());
}

// Centroid of the pixels brighter than `threshold` inside a window around `around`.
Eigen::Vector2d bright_centroid(const hal::ImageBuffer& image, const Eigen::Vector2d& around,
                                int half_window, int threshold) {
  double sx = 0.0, sy = 0.0, n = 0.0;
  for (int y = static_cast<int>(around.y()) - half_window; y <= around.y() + half_window; ++y) {
    for (int x = static_cast<int>(around.x()) - half_window; x <= around.x() + half_window; ++x) {
      if (image.row(y)[x] > threshold) { sx += x; sy += y; n += 1.0; }
    }
  }
  return n > 0 ? Eigen::Vector2d(sx / n, sy / n) : Eigen::Vector2d(-1, -1);
}

void mean_std(const hal::ImageBuffer& image, double& mean, double& stddev) {
  cv::Scalar m, s;
  cv::meanStdDev(cv::Mat(image.height(), image.width(), CV_8UC1,
                         const_cast<std::uint8_t*>(image.data())), m, s);
  mean = m[0];
  stddev = s[0];
}

TEST(SensorsStereoRenderer, MarkerAppearsAtPredictedPixelWithStereoDisparity) {
  FlatDeckWorld world;
  const Eigen::Vector3d marker_D(0.6, -0.3, 0.0);
  world.markers.push_back({marker_D.head<2>(), 0.06, 0.5});  // 12 cm, rotated: no pixel-grid bias
  const StereoCameraModel camera;  // full 1080p defaults
  const double height = 5.0;
  const Eigen::Isometry3d T_D_left = camera_looking_down({0.0, 0.0, height});
  StereoRenderer renderer(camera);
  Pair pair(camera);
  renderer.render(world, SeaSurface{}, T_D_left, SceneLighting{}, 1, pair.left, pair.right);

  const Eigen::Vector3d p_left = T_D_left.inverse() * marker_D;
  const Eigen::Vector2d want_left = camera.project_left(p_left);
  const Eigen::Vector2d want_right = camera.project_right(p_left);
  constexpr int kHalfWindow = 70, kThreshold = 180;  // the marker is ~66 px across, paint ~ 240
  const Eigen::Vector2d got_left = bright_centroid(pair.left, want_left, kHalfWindow, kThreshold);
  const Eigen::Vector2d got_right = bright_centroid(pair.right, want_right, kHalfWindow, kThreshold);
  EXPECT_LT((got_left - want_left).norm(), 0.5) << got_left.transpose() << " vs " << want_left.transpose();
  EXPECT_LT((got_right - want_right).norm(), 0.5) << got_right.transpose() << " vs " << want_right.transpose();
  EXPECT_NEAR(got_left.x() - got_right.x(), camera.fx() * camera.baseline_m / height, 0.5);
  EXPECT_NEAR(got_left.y(), got_right.y(), 0.5);  // rectified: same row
}

TEST(SensorsStereoRenderer, SameSeedSameImagesOtherSeedOtherNoise) {
  FlatDeckWorld world;
  world.add_box("crate", {12.0, -2.0, 0.0}, {14.0, 1.0, 2.0});
  const StereoCameraModel camera = small_camera();
  StereoRenderer renderer(camera);
  const Eigen::Isometry3d T = camera_looking_forward({0.0, 0.0, 3.0}, 0.15);
  Pair a(camera), b(camera), c(camera);
  renderer.render(world, SeaSurface{}, T, SceneLighting{}, 7, a.left, a.right);
  renderer.render(world, SeaSurface{}, T, SceneLighting{}, 7, b.left, b.right);
  renderer.render(world, SeaSurface{}, T, SceneLighting{}, 8, c.left, c.right);
  const std::size_t n = static_cast<std::size_t>(camera.width_px) * camera.height_px;
  EXPECT_TRUE(std::equal(a.left.data(), a.left.data() + n, b.left.data()));
  EXPECT_TRUE(std::equal(a.right.data(), a.right.data() + n, b.right.data()));
  EXPECT_FALSE(std::equal(a.left.data(), a.left.data() + n, c.left.data()));
}

TEST(SensorsStereoRenderer, ThreadCountDoesNotChangeTheImage) {
  FlatDeckWorld world;
  world.add_box("crate", {12.0, -2.0, 0.0}, {14.0, 1.0, 2.0});
  const StereoCameraModel camera = small_camera();
  StereoRendererConfig one_thread;
  one_thread.threads = 1;
  StereoRenderer single(camera, one_thread), dual(camera);
  const Eigen::Isometry3d T = camera_looking_forward({0.0, 0.0, 3.0}, 0.15);
  Pair a(camera), b(camera);
  single.render(world, SeaSurface{}, T, SceneLighting{}, 3, a.left, a.right);
  dual.render(world, SeaSurface{}, T, SceneLighting{}, 3, b.left, b.right);
  const std::size_t n = static_cast<std::size_t>(camera.width_px) * camera.height_px;
  EXPECT_TRUE(std::equal(a.left.data(), a.left.data() + n, b.left.data()));
}

// Block casting (corners cast, planar interiors intersected analytically) must give what a cast
// per pixel gives: the exact geometry of the world double makes both the same to rounding.
struct LeftImageDifference {
  std::size_t pixels = 0, differing = 0;
  int worst = 0;  // largest gray-level difference
};

LeftImageDifference left_image_difference(const Pair& a, const Pair& b) {
  LeftImageDifference diff;
  diff.pixels = static_cast<std::size_t>(a.left.width()) * static_cast<std::size_t>(a.left.height());
  for (std::size_t i = 0; i < diff.pixels; ++i) {
    const int d = std::abs(int{a.left.data()[i]} - int{b.left.data()[i]});
    diff.differing += d > 0;
    diff.worst = std::max(diff.worst, d);
  }
  return diff;
}

TEST(SensorsStereoRenderer, BlockCastingMatchesPerPixelCasting) {
  FlatDeckWorld world;
  world.add_box("crate", {12.0, -2.0, 0.0}, {14.0, 1.0, 2.0});
  world.markers.push_back({{8.0, 0.5}, 0.4, 0.3});
  const StereoCameraModel camera = small_camera();
  // Geometry only: the texture is evaluated in full at every pixel on both sides, without the
  // deck fittings (filtered along the footprint's axes in planar blocks, where the surface's uv
  // map is known, but round where each pixel is cast).
  StereoRendererConfig per_pixel, per_block;
  per_pixel.textures.wear.fitting_pitch_m = 0.0;
  per_block.textures.wear.fitting_pitch_m = 0.0;
  per_pixel.tracer.cast_block_px = 1;
  per_pixel.tracer.coarse_cells_per_block = 0.0;
  per_block.tracer.coarse_cells_per_block = 0.0;
  StereoRenderer blocks(camera, per_block), exact(camera, per_pixel);
  const Eigen::Isometry3d T = camera_looking_forward({0.0, 0.0, 3.0}, 0.05);
  Pair a(camera), b(camera);
  blocks.render(world, SeaSurface{}, T, SceneLighting{}, 5, a.left, a.right);
  exact.render(world, SeaSurface{}, T, SceneLighting{}, 5, b.left, b.right);
  const LeftImageDifference diff = left_image_difference(a, b);
  EXPECT_LE(diff.worst, 1);
  EXPECT_LT(diff.differing, diff.pixels / 1000);
  EXPECT_GT(blocks.last_stats().trace.planar_blocks, 0u);
  EXPECT_LT(blocks.last_stats().trace.world_casts * 4, exact.last_stats().trace.world_casts);
}

// The slowly varying texture layers interpolated from a block's corners: the image differs from
// evaluating them at every pixel by rounding flips of at most one gray level.
TEST(SensorsStereoRenderer, CoarseTextureInterpolationStaysWithinOneGrayLevel) {
  FlatDeckWorld world;
  world.add_box("crate", {12.0, -2.0, 0.0}, {14.0, 1.0, 2.0});
  const StereoCameraModel camera = small_camera();
  StereoRendererConfig full;
  full.tracer.coarse_cells_per_block = 0.0;
  StereoRenderer interpolated(camera), exact(camera, full);
  const Eigen::Isometry3d T = camera_looking_forward({0.0, 0.0, 3.0}, 0.3);
  Pair a(camera), b(camera);
  interpolated.render(world, SeaSurface{}, T, SceneLighting{}, 5, a.left, a.right);
  exact.render(world, SeaSurface{}, T, SceneLighting{}, 5, b.left, b.right);
  const LeftImageDifference diff = left_image_difference(a, b);
  EXPECT_LE(diff.worst, 1);
  // Sub-level errors flip the rounding of a few pixels (more where the photon noise sits near a
  // rounding edge), never more than 2 %.
  EXPECT_LT(diff.differing, diff.pixels / 50);
  std::printf("coarse texture interpolation: %zu of %zu pixels differ by one level\n",
              diff.differing, diff.pixels);
  // The interpolation was used on most of the deck, not skipped.
  const TraceStats& trace = interpolated.last_stats().trace;
  EXPECT_GT(trace.interpolated_texture_blocks * 2, trace.planar_blocks);
  EXPECT_EQ(exact.last_stats().trace.interpolated_texture_blocks, 0u);
}

TEST(SensorsStereoRenderer, NightAndFogAreDarkerOrFlatterThanDay) {
  FlatDeckWorld world;
  world.add_box("crate", {12.0, -2.0, 0.0}, {14.0, 1.0, 2.0});
  world.markers.push_back({{8.0, 0.5}, 0.4, 0.3});
  const StereoCameraModel camera = small_camera();
  StereoRenderer renderer(camera);
  const Eigen::Isometry3d T = camera_looking_forward({0.0, 0.0, 3.0}, 0.1);
  auto stats_for = [&](LightingCondition condition, double& mean, double& stddev) {
    SceneLighting lighting;
    lighting.condition = condition;
    Pair p(camera);
    renderer.render(world, SeaSurface{}, T, lighting, 11, p.left, p.right);
    mean_std(p.left, mean, stddev);
  };
  double day_mean, day_std, night_mean, night_std, fog_mean, fog_std;
  stats_for(LightingCondition::kDay, day_mean, day_std);
  stats_for(LightingCondition::kNight, night_mean, night_std);
  stats_for(LightingCondition::kFog, fog_mean, fog_std);
  EXPECT_LT(night_mean, 0.5 * day_mean);
  EXPECT_LT(night_std, day_std);
  EXPECT_LT(fog_std, 0.7 * day_std);  // auto exposure restores fog's mean, not its contrast
}

TEST(SensorsStereoRenderer, GlareBrightensTheViewTowardTheSun) {
  FlatDeckWorld world;
  const StereoCameraModel camera = small_camera();
  StereoRendererConfig fixed;
  StereoRenderer renderer(camera, fixed);
  const Eigen::Isometry3d T = camera_looking_forward({0.0, 0.0, 3.0}, 0.0);
  SceneLighting lighting;
  lighting.sun_azimuth_deg = 0.0;  // straight ahead, just above the horizon
  lighting.sun_elevation_deg = 5.0;
  lighting.exposure.mode = ExposureMode::kFixed;
  double day_mean, day_std, glare_mean, glare_std;
  Pair p(camera);
  renderer.render(world, SeaSurface{}, T, lighting, 2, p.left, p.right);
  mean_std(p.left, day_mean, day_std);
  lighting.condition = LightingCondition::kGlare;
  renderer.render(world, SeaSurface{}, T, lighting, 2, p.left, p.right);
  mean_std(p.left, glare_mean, glare_std);
  EXPECT_GT(glare_mean, day_mean + 10.0);
}

// ORB corners per image row in the far deck band (40..120 m ahead) and the near band (12 m ahead
// to the bottom), for a camera 3 m up at the stern looking toward the bow over bare deck.
struct CornerDensity {
  double far = 0.0, near = 0.0;
  double far_count = 0.0, near_count = 0.0;
};

CornerDensity orb_density(const StereoRendererConfig& config) {
  FlatDeckWorld world;
  const StereoCameraModel camera;  // 1080p: the resolution the front end sees
  StereoRenderer renderer(camera, config);
  const Eigen::Vector3d position(-140.0, 0.0, 3.0);
  const Eigen::Isometry3d T = camera_looking_forward(position, 0.12);
  Pair p(camera);
  renderer.render(world, SeaSurface{}, T, SceneLighting{}, 4, p.left, p.right);
  auto row_at_range = [&](double range) {  // the row where the deck lies `range` m ahead
    const Eigen::Vector3d p_cam = T.inverse() * (position + Eigen::Vector3d(range, 0.0, -3.0));
    return static_cast<int>(camera.project_left(p_cam).y());
  };
  const int far_top = row_at_range(120.0), far_bottom = row_at_range(40.0);
  const int near_top = row_at_range(12.0), near_bottom = camera.height_px;
  EXPECT_LT(far_top, far_bottom);
  EXPECT_LT(far_bottom, near_top);
  // A low FAST threshold so the smooth non-skid texture yields corners at all; the comparison
  // between bands is what matters.
  constexpr int kFastThreshold = 7, kMaxFeatures = 20000;
  auto orb = cv::ORB::create(kMaxFeatures, 1.2f, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, kFastThreshold);
  std::vector<cv::KeyPoint> keypoints;
  orb->detect(as_mat(p.left), keypoints);
  CornerDensity d;
  for (const cv::KeyPoint& k : keypoints) {
    if (k.pt.y >= far_top && k.pt.y < far_bottom) d.far_count += 1;
    if (k.pt.y >= near_top && k.pt.y < near_bottom) d.near_count += 1;
  }
  d.far = d.far_count / (far_bottom - far_top);
  d.near = d.near_count / (near_bottom - near_top);
  return d;
}

// Realism: the texture is band-limited by the pixel footprint, so the far deck fades to its mean
// instead of aliasing into speckle that ORB would take for corners.
TEST(SensorsStereoRenderer, FarDeckHasNoMoreOrbCornersPerAreaThanNearDeck) {
  const CornerDensity filtered = orb_density(StereoRendererConfig{});
  EXPECT_GT(filtered.near_count, 0.0);
  EXPECT_LE(filtered.far, filtered.near) << "far " << filtered.far_count << " near " << filtered.near_count;
  // Control: point-sampling the same texture aliases, and the check above then fails.
  StereoRendererConfig point_sampled;
  point_sampled.tracer.texture_filter_px = 0.0;
  const CornerDensity aliased = orb_density(point_sampled);
  EXPECT_GT(aliased.far, aliased.near) << "far " << aliased.far_count << " near " << aliased.near_count;
}

TEST(SensorsStereoRenderer, RefusesTooSmallBuffers) {
  FlatDeckWorld world;
  const StereoCameraModel camera = small_camera();
  StereoRenderer renderer(camera);
  hal::ImageBuffer small(16), ok(static_cast<std::size_t>(camera.width_px) * camera.height_px);
  EXPECT_THROW(renderer.render(world, SeaSurface{}, Eigen::Isometry3d::Identity(), SceneLighting{}, 0,
                               small, ok),
               std::invalid_argument);
}

}  // namespace
}  // namespace deckloc::sim
