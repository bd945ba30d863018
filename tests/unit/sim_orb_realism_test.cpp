// Realism of the simulated camera judged by an independent tool, OpenCV's ORB (not the project's
// visual odometry): in every scenario, how many ORB features a frame offers, how evenly they
// cover the image, and how many of them lie on the moving sea (outliers for odometry) against
// the deck. Each keypoint is labelled by casting its pixel's ray into the same world the frame
// was rendered from. Frames at half resolution (960x540) keep the test quick; the figures are
// printed for the record.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>

#include "firmware_app/config/config_loader.hpp"
#include "firmware_app/service/backend_factory.hpp"
#include "hal/image_buffer.hpp"
#include "sim_hal/sensors/stereo_renderer.hpp"
#include "sim_hal/sim_backend/sim_world_state.hpp"

namespace deckloc::app {
namespace {

namespace fs = std::filesystem;

constexpr int kOrbFeatures = 2000;        // ORB-SLAM2's stereo setting for KITTI-size frames
constexpr int kGridColumns = 16, kGridRows = 9;  // spread: cells holding at least one keypoint
const std::vector<double> kFrameTimesS = {5.0, 30.0, 50.0, 75.0};

struct FrameFeatures {
  int keypoints = 0;
  int occupied_cells = 0;
  int on_sea = 0;
  int on_deck = 0;  // non-skid and paint
};

struct ScenarioFeatures {
  std::vector<FrameFeatures> frames;
  double mean_keypoints() const {
    double sum = 0.0;
    for (const FrameFeatures& f : frames) sum += f.keypoints;
    return sum / static_cast<double>(frames.size());
  }
};

FrameFeatures orb_features_at(const sim::SimWorldState& state, sim::StereoRenderer& renderer,
                              double t) {
  const sim::StereoCameraModel& camera = state.scenario().camera;
  hal::ImageBuffer left(static_cast<std::size_t>(camera.width_px) * camera.height_px),
      right(static_cast<std::size_t>(camera.width_px) * camera.height_px);
  left.resize(camera.width_px, camera.height_px);
  right.resize(camera.width_px, camera.height_px);
  const Eigen::Isometry3d T_D_camera = state.T_D_camera(t);
  const sim::SeaSurface sea = state.sea_at(t);
  renderer.render(state.world(), sea, T_D_camera, state.lighting_at(t), 7, left, right);
  const cv::Mat image(camera.height_px, camera.width_px, CV_8UC1, left.data());
  std::vector<cv::KeyPoint> keypoints;
  cv::ORB::create(kOrbFeatures)->detect(image, keypoints);

  FrameFeatures f;
  f.keypoints = static_cast<int>(keypoints.size());
  std::vector<bool> occupied(kGridColumns * kGridRows, false);
  for (const cv::KeyPoint& k : keypoints) {
    const int col = std::min(kGridColumns - 1, static_cast<int>(k.pt.x * kGridColumns / camera.width_px));
    const int row = std::min(kGridRows - 1, static_cast<int>(k.pt.y * kGridRows / camera.height_px));
    occupied[static_cast<std::size_t>(row * kGridColumns + col)] = true;
    const Eigen::Vector3d ray_camera((k.pt.x - camera.cx_px) / camera.fx(),
                                     (k.pt.y - camera.cy_px) / camera.fy(), 1.0);
    sim::RayHit hit;
    const Eigen::Vector3d direction_D = (T_D_camera.linear() * ray_camera).normalized();
    if (!state.world().cast(T_D_camera.translation(), direction_D, 1e4, sea, hit)) continue;
    const sim::SurfaceKind kind = state.world().materials()[hit.material].kind;
    f.on_sea += kind == sim::SurfaceKind::kSea;
    f.on_deck += kind == sim::SurfaceKind::kDeck || kind == sim::SurfaceKind::kPaint;
  }
  for (bool o : occupied) f.occupied_cells += o;
  return f;
}

std::map<std::string, ScenarioFeatures> measure_all_scenarios() {
  std::map<std::string, ScenarioFeatures> result;
  for (const auto& e : fs::directory_iterator(fs::path(DECKLOC_SOURCE_DIR) / "config" / "scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    const ServiceConfig cfg = load_config(e.path().string(), {"sim.camera_scale=0.5"});
    const sim::SimWorldState state(sim_scenario_of(cfg));
    sim::StereoRenderer renderer(state.scenario().camera);
    ScenarioFeatures& s = result[e.path().stem().string()];
    for (double t : kFrameTimesS) s.frames.push_back(orb_features_at(state, renderer, t));
  }
  return result;
}

const std::map<std::string, ScenarioFeatures>& all_scenarios() {
  static const std::map<std::string, ScenarioFeatures> measured = [] {
    auto m = measure_all_scenarios();
    for (const auto& [name, s] : m) {
      for (std::size_t i = 0; i < s.frames.size(); ++i) {
        const FrameFeatures& f = s.frames[i];
        std::printf("ORB %-17s t=%4.0f s: %4d keypoints, %3d/%d grid cells, %4d on deck, %3d on sea\n",
                    name.c_str(), kFrameTimesS[i], f.keypoints, f.occupied_cells,
                    kGridColumns * kGridRows, f.on_deck, f.on_sea);
      }
    }
    return m;
  }();
  return measured;
}

bool is_night(const std::string& scenario, double t) {
  return scenario == "visual_degraded" && t > 35.0 && t < 60.0;  // its lighting fault
}

// By day every frame offers ORB corners spread over the image below the horizon (the sky
// above it is featureless), and the deck itself - grain, stains, paint and tie-down fittings -
// always contributes, even where the view is mostly sea (the end of the route faces the bow).
// Floors sit ~30 % under the figures measured when the test was written (printed above).
TEST(SimOrbRealism, DaylightFramesOfferSpreadCornersIncludingTheDeck) {
  for (const auto& [name, s] : all_scenarios()) {
    for (std::size_t i = 0; i < s.frames.size(); ++i) {
      if (is_night(name, kFrameTimesS[i])) continue;
      SCOPED_TRACE(name + " t=" + std::to_string(kFrameTimesS[i]));
      EXPECT_GE(s.frames[i].keypoints, 50);
      EXPECT_GE(s.frames[i].on_deck, 50);
      EXPECT_GE(s.frames[i].occupied_cells, 14);  // ~10 % of the grid
    }
  }
}

// A busy deck (parked aircraft, crates, crew, the island) gives several hundred corners per
// frame on average; the cleared deck of lidar_degenerate far fewer, but still some.
TEST(SimOrbRealism, BusyDeckIsRicherThanTheClearedDeck) {
  const auto& all = all_scenarios();
  for (const char* busy : {"nominal", "rough_sea", "lidar_dropout", "camera_freeze", "extrinsic_shift"}) {
    SCOPED_TRACE(busy);
    EXPECT_GE(all.at(busy).mean_keypoints(), 400.0);
  }
  const double cleared = all.at("lidar_degenerate").mean_keypoints();
  EXPECT_GE(cleared, 100.0);
  EXPECT_LT(cleared * 1.5, all.at("nominal").mean_keypoints());
}

// The moving sea is in view and offers features (outliers the VO must reject), but the deck
// offers far more.
TEST(SimOrbRealism, SeaFeaturesExistButTheDeckDominates) {
  int sea = 0, deck = 0;
  for (const auto& [name, s] : all_scenarios()) {
    for (const FrameFeatures& f : s.frames) {
      sea += f.on_sea;
      deck += f.on_deck;
    }
  }
  std::printf("ORB over all scenarios: %d on sea, %d on deck (ratio %.3f)\n", sea, deck,
              static_cast<double>(sea) / deck);
  EXPECT_GT(sea, 0);
  EXPECT_LT(sea * 4, deck);
}

// The night stretch of visual_degraded starves ORB compared with the same place by day.
TEST(SimOrbRealism, TheNightStretchStarvesOrb) {
  const ScenarioFeatures& degraded = all_scenarios().at("visual_degraded");
  const ScenarioFeatures& nominal = all_scenarios().at("nominal");
  ASSERT_TRUE(is_night("visual_degraded", kFrameTimesS[2]));
  EXPECT_LT(degraded.frames[2].keypoints * 4, nominal.frames[2].keypoints);
}

}  // namespace
}  // namespace deckloc::app
