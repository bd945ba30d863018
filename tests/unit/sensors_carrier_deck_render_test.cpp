// The stereo renderer on the real carrier deck scene (config/scenes/carrier_deck.yaml): a camera
// 1.6 m above the deck, level, looking toward the bow. Checks that a visual odometry front end
// would find corners on the bare non-skid deck at ORB's default FAST threshold, and that the
// auto exposure keeps the sky from burning out.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "sim_hal/sensors/stereo_renderer.hpp"

namespace deckloc::sim {
namespace {

Eigen::Isometry3d level_camera_toward_bow(const Eigen::Vector3d& position_D) {
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();  // camera x = -D y (right = starboard)
  R.col(1) = -Eigen::Vector3d::UnitZ();  // camera y = -D z (down)
  R.col(2) = Eigen::Vector3d::UnitX();   // camera z = +D x (forward)
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = position_D;
  return T;
}

struct DeckView {
  std::unique_ptr<DeckWorld> world;
  StereoCameraModel camera;  // 1080p: what the front end sees
  Eigen::Isometry3d T_D_left = level_camera_toward_bow({-110.0, 0.0, 1.6});
  hal::ImageBuffer left, right;
  std::uint16_t non_skid = 0;

  DeckView()
      : world(DeckWorld::load(DECKLOC_SOURCE_DIR "/config/scenes/carrier_deck.yaml")),
        left(static_cast<std::size_t>(camera.width_px) * camera.height_px),
        right(static_cast<std::size_t>(camera.width_px) * camera.height_px) {
    const auto& materials = world->materials();
    for (std::size_t i = 0; i < materials.size(); ++i) {
      if (materials[i].name == "non_skid") non_skid = static_cast<std::uint16_t>(i);
    }
    StereoRenderer renderer(camera);
    renderer.render(*world, SeaSurface{}, T_D_left, SceneLighting{}, 9, left, right);
  }

  // What the left camera's ray through pixel (x, y) hits; false for sky.
  bool cast(double x, double y, RayHit& hit) const {
    const Eigen::Vector3d ray_C((x - camera.cx_px) / camera.fx(), (y - camera.cy_px) / camera.fy(), 1.0);
    const Eigen::Vector3d ray_D = (T_D_left.linear() * ray_C).normalized();
    return world->cast(T_D_left.translation(), ray_D, 5000.0, SeaSurface{}, hit);
  }
  // The pixel and its neighbourhood (an ORB patch) see only bare non-skid deck.
  bool bare_deck(double x, double y) const {
    constexpr double kHalfPatch = 12.0;
    for (double dy : {-kHalfPatch, 0.0, kHalfPatch}) {
      for (double dx : {-kHalfPatch, 0.0, kHalfPatch}) {
        RayHit hit;
        if (!cast(x + dx, y + dy, hit) || hit.material != non_skid) return false;
      }
    }
    return true;
  }
};

const DeckView& view() {
  static const DeckView v;
  return v;
}

TEST(SensorsCarrierDeckRender, OrbFindsCornersOnBareDeckAtDefaultThreshold) {
  const DeckView& v = view();
  cv::Mat image(v.camera.height_px, v.camera.width_px, CV_8UC1,
                const_cast<std::uint8_t*>(v.left.data()));
  auto orb = cv::ORB::create(2000);  // defaults: FAST threshold 20
  std::vector<cv::KeyPoint> keypoints;
  orb->detect(image, keypoints);
  int lower = 0, bare = 0, bare_near = 0, bare_far = 0;
  const double horizon = v.camera.cy_px;
  for (const cv::KeyPoint& k : keypoints) {
    if (k.pt.y < horizon) continue;
    ++lower;
    if (!v.bare_deck(k.pt.x, k.pt.y)) continue;
    ++bare;
    // Deck 1.6 m below the camera: row cy + 50 is ~87 m ahead, the bottom row ~3 m.
    if (k.pt.y > horizon + 250) ++bare_near;
    else ++bare_far;
  }
  std::printf("ORB (FAST 20): %zu keypoints, %d in the lower half, %d on bare deck (%d near, %d far)\n",
              keypoints.size(), lower, bare, bare_near, bare_far);
  EXPECT_GE(bare, 100);
  EXPECT_GE(bare_near, 20);
  // Beyond ~20 m the centimetre grain has faded (band limit): only the metre-scale stains, tyre
  // marks and coarse octaves remain, which give fewer corners.
  EXPECT_GE(bare_far, 5);
}

TEST(SensorsCarrierDeckRender, SkyIsBrightButNotBurntOut) {
  const DeckView& v = view();
  constexpr int kStep = 8;
  int sky = 0, saturated = 0;
  double sky_sum = 0.0;
  for (int y = 0; y < v.camera.height_px / 2; y += kStep) {
    for (int x = 0; x < v.camera.width_px; x += kStep) {
      RayHit hit;
      if (v.cast(x, y, hit)) continue;
      const int gray = v.left.row(y)[x];
      ++sky;
      saturated += gray == 255;
      sky_sum += gray;
    }
  }
  ASSERT_GT(sky, 1000);
  const double saturated_fraction = static_cast<double>(saturated) / sky;
  std::printf("sky: %d samples, mean gray %.1f, %.1f %% saturated\n", sky, sky_sum / sky,
              100.0 * saturated_fraction);
  EXPECT_LT(saturated_fraction, 0.5);
  EXPECT_GT(sky_sum / sky, 150.0);  // still the brightest thing in a day scene
}

TEST(SensorsCarrierDeckRender, NearDeckShowsVisibleGrain) {
  const DeckView& v = view();
  // Bottom band of the image: deck 3..6 m ahead, straight ahead but clear of the centre line.
  std::vector<double> grays;
  for (int y = v.camera.height_px - 250; y < v.camera.height_px; y += 2) {
    for (int x = 100; x < 800; x += 2) {
      if (v.bare_deck(x, y)) grays.push_back(v.left.row(y)[x]);
      if (grays.size() > 20000) break;
    }
  }
  ASSERT_GT(grays.size(), 1000u);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grays, mean, stddev);
  // Exposure: judged on all the bare deck in view, since a near patch's mean depends on which
  // stain (albedo x 1 +- 0.45) happens to lie there.
  std::vector<double> all_deck;
  for (int y = v.camera.height_px / 2; y < v.camera.height_px; y += 4) {
    for (int x = 0; x < v.camera.width_px; x += 4) {
      if (v.bare_deck(x, y)) all_deck.push_back(v.left.row(y)[x]);
    }
  }
  const double deck_mean = cv::mean(all_deck)[0];
  std::printf("near bare deck: mean gray %.1f, std %.1f; all bare deck in view: mean %.1f\n",
              mean[0], stddev[0], deck_mean);
  EXPECT_GT(stddev[0], 15.0);
  EXPECT_GT(mean[0], 25.0);  // not crushed to black even in a stain
  EXPECT_GT(deck_mean, 40.0);
  EXPECT_LT(deck_mean, 200.0);
}

}  // namespace
}  // namespace deckloc::sim
