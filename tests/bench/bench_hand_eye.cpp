// Hand-eye calibration (eq. 1) solve time over a typical sliding window: 60 motion pairs of 0.5 s
// (30 s of taxiing), planar with shake, odometry noise 5 mm / 1 mrad. Issue 6's target: <= 5 ms.
// Reported as CPU time of the thread (the machine is shared).
#include <benchmark/benchmark.h>

#include "../unit/calibration_hand_eye_motions.hpp"
#include "estimation/calibration/hand_eye_calibration.hpp"

namespace {

using namespace deckloc;

void solve(benchmark::State& state, bool planar) {
  const Eigen::Isometry3d X = test::example_T_camera_lidar();
  test::MotionSpec spec;
  spec.pairs = static_cast<int>(state.range(0));
  spec.planar = planar;
  spec.max_yaw_rad = 0.4;
  const auto pairs = test::synthetic_motion_pairs(X, spec, {});
  const Eigen::Isometry3d prior = test::make_pose(Eigen::Vector3d(0.05, -0.05, 0.05), Eigen::Vector3d(0.03, -0.03, 0.03)) * X;
  est::calib::HandEyeConfig config;
  config.rotation_sigma_rad = 0.0014;
  config.translation_sigma_m = 0.007;
  int iterations = 0;
  for (auto _ : state) {
    const est::calib::HandEyeResult r = est::calib::calibrate_hand_eye(pairs, prior, config);
    benchmark::DoNotOptimize(r.T_camera_lidar);
    iterations = r.iterations;
  }
  state.counters["ceres_iterations"] = iterations;
}

void BM_HandEyePlanar(benchmark::State& state) { solve(state, true); }
void BM_HandEyeGeneral(benchmark::State& state) { solve(state, false); }

}  // namespace

BENCHMARK(BM_HandEyePlanar)->Arg(20)->Arg(60)->Arg(120)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_HandEyeGeneral)->Arg(60)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_MAIN();
