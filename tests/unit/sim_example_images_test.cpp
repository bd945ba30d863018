// Example frames of the simulator for a person to look at — day, night, fog, and the cleared
// deck — written to build/test_output/sim_examples/, with the checks that make them honest:
// night is darker, fog flatter, and the cleared deck gives the lidar far fewer returns above
// the deck (what makes lidar odometry degenerate there).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "sim_hal/replay/kitti_image_io.hpp"
#include "sim_hal/sim_backend/sim_backend.hpp"

namespace deckloc::sim {
namespace {

constexpr double kScale = 0.25;  // 480 x 270: the paper camera's field of view, quick to render
const std::string kScenes = std::string(DECKLOC_SOURCE_DIR) + "/config/scenes/";

SimScenario example_scenario(const std::string& scene, LightingCondition lighting) {
  SimScenario s = default_sim_scenario(kScenes + scene);
  s.trajectory.taxi.waypoints = {{Eigen::Vector2d(-120, 0), 2.0}, {Eigen::Vector2d(-100, 0), 0.0}};
  s.duration_s = 0.5;
  s.lighting.condition = lighting;
  s.camera = s.camera.scaled(kScale);
  return s;
}

struct Frame {
  hal::StereoFrame stereo;
  double mean = 0, stddev = 0;
};

Frame render_first(const SimScenario& s, const std::string& name) {
  auto sim = SimBackend::open(s);
  Frame f;
  const auto pixels = static_cast<std::size_t>(s.camera.width_px * s.camera.height_px);
  f.stereo.left = hal::ImageBuffer(pixels);
  f.stereo.right = hal::ImageBuffer(pixels);
  EXPECT_EQ(sim->stereo_camera()->read(f.stereo), hal::ReadStatus::kOk);
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < pixels; ++i) {
    const double v = f.stereo.left.data()[i];
    sum += v;
    sum2 += v * v;
  }
  f.mean = sum / static_cast<double>(pixels);
  f.stddev = std::sqrt(std::max(0.0, sum2 / static_cast<double>(pixels) - f.mean * f.mean));
  const std::filesystem::path dir = std::filesystem::path(DECKLOC_TEST_OUTPUT_DIR) / "sim_examples";
  std::filesystem::create_directories(dir);
  write_gray_png((dir / (name + ".png")).string(), f.stereo.left);
  return f;
}

std::size_t lidar_returns_above_deck(const SimScenario& s) {
  auto sim = SimBackend::open(s);
  hal::LidarScan scan;
  scan.reserve(32 * 360);
  EXPECT_EQ(sim->lidar()->read(scan), hal::ReadStatus::kOk);
  // The lidar sits 3.2 m above the deck; returns from more than 0.5 m above the deck plane
  // come from objects, aircraft and the island: the vertical structure LOAM's edges need.
  std::size_t above = 0;
  for (const hal::LidarPoint& p : scan) above += p.z > -3.2f + 0.5f;
  return above;
}

TEST(SimExampleImages, DayNightFogAndTheClearedDeck) {
  const Frame day = render_first(example_scenario("carrier_deck.yaml", LightingCondition::kDay), "day");
  const Frame night = render_first(example_scenario("carrier_deck.yaml", LightingCondition::kNight), "night");
  const Frame fog = render_first(example_scenario("carrier_deck.yaml", LightingCondition::kFog), "fog");
  const Frame cleared =
      render_first(example_scenario("carrier_deck_cleared.yaml", LightingCondition::kDay), "cleared_deck");
  EXPECT_LT(night.mean, 0.5 * day.mean);
  EXPECT_LT(fog.stddev, day.stddev);
  EXPECT_GT(cleared.stddev, 0.0);
  const std::size_t busy_above =
      lidar_returns_above_deck(example_scenario("carrier_deck.yaml", LightingCondition::kDay));
  const std::size_t cleared_above =
      lidar_returns_above_deck(example_scenario("carrier_deck_cleared.yaml", LightingCondition::kDay));
  EXPECT_LT(cleared_above * 2, busy_above) << "busy " << busy_above << ", cleared " << cleared_above;
  std::printf("examples in %s/sim_examples: day mean %.1f std %.1f, night mean %.1f, fog std %.1f; "
              "lidar returns above the deck: busy %zu, cleared %zu\n",
              DECKLOC_TEST_OUTPUT_DIR, day.mean, day.stddev, night.mean, fog.stddev, busy_above,
              cleared_above);
}

}  // namespace
}  // namespace deckloc::sim
