// Throughput of the simulated sensors: stereo pairs per second at 1080p and lidar scans per
// second, against the analytic test-double world and (when it loads) the Embree carrier deck.
// The argument of the stereo benchmarks is cast_block_px (1 = one world cast per pixel). Run:
//   build/bin/bench_sim_sensors --benchmark_repetitions=3 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <memory>
#include <string>

#include "sim_hal/sensors/spinning_lidar.hpp"
#include "sim_hal/sensors/stereo_renderer.hpp"
#include "sim_hal/sensors/test_support/flat_deck_world.hpp"

namespace deckloc::sim {
namespace {

constexpr double kCameraHeightM = 3.0, kCameraPitchRad = 0.1, kLidarHeightM = 3.2;
const Eigen::Vector3d kAircraftStart(-100.0, 5.0, 0.0);  // on deck, aft of midships

const DeckWorld& flat_world() {
  static const testing::FlatDeckWorld world = [] {
    testing::FlatDeckWorld w;
    w.add_box("crate", {-80.0, 2.0, 0.0}, {-78.0, 4.0, 1.5});
    w.markers.push_back({{-90.0, 5.0}, 0.5, 0.4});
    return w;
  }();
  return world;
}

// The real scene, or null (the benchmark then reports the error) if it is missing or broken.
const DeckWorld* carrier_world(std::string& error) {
  static std::string load_error;
  static const std::unique_ptr<DeckWorld> world = []() -> std::unique_ptr<DeckWorld> {
#ifdef DECKLOC_SOURCE_DIR
    try {
      return DeckWorld::load(std::string(DECKLOC_SOURCE_DIR) + "/config/scenes/carrier_deck.yaml");
    } catch (const std::exception& e) {
      load_error = e.what();
    }
#else
    load_error = "DECKLOC_SOURCE_DIR not defined";
#endif
    return nullptr;
  }();
  error = load_error;
  return world.get();
}

Eigen::Isometry3d camera_toward_bow() {
  Eigen::Matrix3d R;
  R.col(2) = Eigen::Vector3d(std::cos(kCameraPitchRad), 0.0, -std::sin(kCameraPitchRad));
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = R.col(2).cross(R.col(0));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = kAircraftStart + Eigen::Vector3d(0.0, 0.0, kCameraHeightM);
  return T;
}

void render_pairs(benchmark::State& state, const DeckWorld& world) {
  const StereoCameraModel camera;
  StereoRendererConfig config;
  config.tracer.cast_block_px = static_cast<int>(state.range(0));
  StereoRenderer renderer(camera, config);
  const std::size_t pixels = static_cast<std::size_t>(camera.width_px) * camera.height_px;
  hal::ImageBuffer left(pixels), right(pixels);
  const Eigen::Isometry3d T = camera_toward_bow();
  std::uint64_t seed = 0;
  const std::clock_t cpu_start = std::clock();  // process CPU time: all render threads
  for (auto _ : state) {
    renderer.render(world, SeaSurface{}, T, SceneLighting{}, ++seed, left, right);
    benchmark::DoNotOptimize(left.data());
  }
  const double cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  state.SetItemsProcessed(state.iterations());  // items = stereo pairs
  // CPU seconds of all threads per pair: on an otherwise idle machine with `threads` cores the
  // pair rate is about threads / this (the wall-clock rate suffers from other load).
  state.counters["process_cpu_ms_per_pair"] =
      state.iterations() > 0 ? 1e3 * cpu_s / static_cast<double>(state.iterations()) : 0.0;
  state.counters["casts_per_pair"] = static_cast<double>(renderer.last_stats().trace.world_casts);
}

void BM_StereoPair1080p_FlatDeck(benchmark::State& state) { render_pairs(state, flat_world()); }
BENCHMARK(BM_StereoPair1080p_FlatDeck)->Arg(4)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StereoPair1080p_CarrierDeck(benchmark::State& state) {
  std::string error;
  const DeckWorld* world = carrier_world(error);
  if (world == nullptr) {
    state.SkipWithError(("carrier deck did not load: " + error).c_str());
    return;
  }
  render_pairs(state, *world);
}
BENCHMARK(BM_StereoPair1080p_CarrierDeck)->Arg(4)->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void scan_sweeps(benchmark::State& state, const DeckWorld& world) {
  const SpinningLidar lidar;
  MaterialTextures textures;  // as the simulator's lidar device: reflectivity with the albedo's pattern
  textures.update(world.materials());
  hal::LidarScan scan;
  scan.reserve(lidar.config().max_points());
  const LidarPoseAt pose_at = [](double t) {  // taxiing toward the bow at 5 m/s
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = kAircraftStart + Eigen::Vector3d(5.0 * t, 0.0, kLidarHeightM);
    return T;
  };
  std::uint64_t seed = 0;
  LidarScanStats stats;
  for (auto _ : state) {
    stats = lidar.scan(world, SeaSurface{}, 0.0, pose_at, ++seed, scan, &textures);
    benchmark::DoNotOptimize(scan.begin());
  }
  state.SetItemsProcessed(state.iterations());  // items = scans
  state.counters["points"] = static_cast<double>(stats.points);
}

void BM_LidarScan_FlatDeck(benchmark::State& state) { scan_sweeps(state, flat_world()); }
BENCHMARK(BM_LidarScan_FlatDeck)->Unit(benchmark::kMillisecond);

void BM_LidarScan_CarrierDeck(benchmark::State& state) {
  std::string error;
  const DeckWorld* world = carrier_world(error);
  if (world == nullptr) {
    state.SkipWithError(("carrier deck did not load: " + error).c_str());
    return;
  }
  scan_sweeps(state, *world);
}
BENCHMARK(BM_LidarScan_CarrierDeck)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace deckloc::sim

BENCHMARK_MAIN();
