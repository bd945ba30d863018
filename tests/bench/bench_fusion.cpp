// Time per fusion update (one FusionEstimator::add that completes a node: the gates, the Ceres
// solve of the window and the latest node's covariance) on synthetic visual (30 Hz) and lidar
// (10 Hz) odometry streams of a weaving taxi (tests/unit/fusion_test_streams.hpp), for several
// window sizes, with the gyro's samples (100 Hz) fed before each measurement as the service does
// (the arbiter and the gyro's rotation factor at every node). Counters: mean, p50, p99 and max of the thread's CPU time per node update
// (cpu_*, what the update costs whatever else runs) and of its wall time; the target is
// p99 <= 2 ms at the configured window (fusion.window_nodes, 10).
//   build/bin/bench_fusion
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <string>
#include <vector>

#include "tests/unit/fusion_test_streams.hpp"

namespace deckloc {
namespace {

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double wall_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void add_distribution(benchmark::State& state, const std::string& prefix, std::vector<double> ms) {
  if (ms.empty()) return;
  std::sort(ms.begin(), ms.end());
  double sum = 0;
  for (double v : ms) sum += v;
  state.counters[prefix + "mean_ms"] = sum / static_cast<double>(ms.size());
  state.counters[prefix + "p50_ms"] = ms[ms.size() / 2];
  state.counters[prefix + "p99_ms"] = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
  state.counters[prefix + "max_ms"] = ms.back();
}

void BM_FusionUpdate(benchmark::State& state) {
  test::StreamOptions o;
  o.duration_s = 60.0;
  const std::vector<test::StreamEvent> events = test::make_streams(o);
  const std::vector<est::fusion::GyroSample> gyro = test::gyro_of_truth(o.duration_s);
  est::fusion::FusionConfig config = test::stream_fusion_config();
  config.window_nodes = static_cast<int>(state.range(0));
  std::vector<double> cpu, wall;
  for (auto _ : state) {
    est::fusion::FusionEstimator f = test::make_estimator(config);
    cpu.clear();
    wall.clear();
    std::size_t g = 0;
    for (const test::StreamEvent& e : events) {
      while (g < gyro.size() && gyro[g].t_s <= e.stamp_s) f.add_gyro(gyro[g++]);
      const std::uint64_t nodes_before = f.counters().nodes;
      const double c0 = thread_cpu_ms(), w0 = wall_ms();
      f.add(e.m);
      const double c1 = thread_cpu_ms(), w1 = wall_ms();
      est::fusion::FusedPose p;
      while (f.pop_fused(p)) benchmark::DoNotOptimize(p);
      if (f.counters().nodes > nodes_before) {
        cpu.push_back(c1 - c0);
        wall.push_back(w1 - w0);
      }
    }
  }
  state.counters["nodes"] = static_cast<double>(cpu.size());
  add_distribution(state, "cpu_", cpu);
  add_distribution(state, "wall_", wall);
}
BENCHMARK(BM_FusionUpdate)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace deckloc

BENCHMARK_MAIN();
