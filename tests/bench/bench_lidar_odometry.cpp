// Time per sweep of the lidar odometry (feature extraction, IMU-aided prediction, deskew,
// scan-to-scan, scan-to-map and map update: one LidarOdometry::process call) on one core, on the
// sweeps and IMU samples of the simulator's nominal scenario (32 x 360, generated in-process with
// the camera disabled), configured as the service configures it. Sweeps are processed in order,
// as the service does; the counters give the mean and the 99th percentile per sweep, of the wall
// time and of the thread's CPU time (cpu_*: what the sweep costs, whatever else runs).
//   build/bin/bench_lidar_odometry
//   build/bin/bench_lidar_odometry --benchmark_filter=Nominal/300   # 30 s of the run
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimation/lidar_odometry/lidar_odometry.hpp"
#include "firmware_app/config/config_loader.hpp"
#include "firmware_app/service/backend_factory.hpp"
#include "firmware_app/service/processing_tasks.hpp"

namespace deckloc {
namespace {

constexpr int kMaxSweeps = 1000;  // the whole 100 s nominal run

// CPU time of the calling thread: on a shared machine the wall time per sweep also counts the
// time other processes held the core; the "on one core" figure is this one.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

// Mean, 50th, 99th percentile and maximum of `ms` as benchmark counters named prefix + "_ms".
void add_distribution(benchmark::State& state, const std::string& prefix, const std::vector<double>& ms) {
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0;
  for (double v : ms) sum += v;
  state.counters[prefix + "mean_ms"] = sum / static_cast<double>(ms.size());
  state.counters[prefix + "p50_ms"] = sorted[sorted.size() / 2];
  state.counters[prefix + "p99_ms"] = sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)];
  state.counters[prefix + "max_ms"] = sorted.back();
}

struct Recording {
  std::vector<est::lo::LidarSweep> sweeps;
  est::lo::InertialSamples imu;  // the whole run's, in time order
  est::lo::LidarOdometryConfig config;
  std::string error;
};

// The nominal scenario's sweeps, cast once for all benchmarks.
const Recording& nominal_sweeps() {
  static const Recording rec = [] {
    Recording r;
    try {
      const app::ServiceConfig cfg = app::load_config(
          std::string(DECKLOC_SOURCE_DIR) + "/config/scenarios/nominal.yaml", {"sensors.camera.enabled=false"});
      const std::unique_ptr<hal::Backend> backend = app::open_backend(cfg);
      r.config = app::lidar_odometry_config_of(cfg, backend->rig());
      hal::LidarScan scan;
      scan.reserve(r.config.max_points);
      hal::Lidar* lidar = backend->lidar();
      hal::Imu* imu = backend->imu();
      while (lidar->next_sample_time() && static_cast<int>(r.sweeps.size()) < kMaxSweeps) {
        // The IMU samples that reach the service before the scan, as the acquisition sends them.
        const std::optional<TimeNs> available = lidar->next_available_time();
        hal::ImuSample sample;
        while (imu != nullptr && available && imu->next_sample_time() && *imu->next_sample_time() <= *available) {
          if (imu->read(sample) == hal::ReadStatus::kOk) r.imu.push_back(app::inertial_sample_of(sample));
        }
        if (lidar->read(scan) != hal::ReadStatus::kOk) continue;
        est::lo::LidarSweep s;
        s.stamp_s = to_seconds(scan.stamp);
        s.duration_s = to_seconds(scan.sweep_duration);
        for (const hal::LidarPoint& p : scan) {
          s.points.push_back({p.x, p.y, p.z, p.intensity, p.time_offset_s, p.ring});
        }
        r.sweeps.push_back(std::move(s));
      }
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    return r;
  }();
  return rec;
}

void BM_LidarOdometryNominal(benchmark::State& state) {
  const Recording& rec = nominal_sweeps();
  if (!rec.error.empty() || rec.sweeps.empty()) {
    state.SkipWithError(("no sweeps: " + rec.error).c_str());
    return;
  }
  const std::size_t count = std::min(rec.sweeps.size(), static_cast<std::size_t>(state.range(0)));
  std::vector<double> ms, cpu_ms;
  ms.reserve(count);
  cpu_ms.reserve(count);
  for (auto _ : state) {
    state.PauseTiming();
    est::lo::LidarOdometry lo(rec.config);  // a fresh run each iteration: allocation is not timed
    ms.clear();
    cpu_ms.clear();
    state.ResumeTiming();
    for (std::size_t i = 0; i < count; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_ms();
      benchmark::DoNotOptimize(lo.process(rec.sweeps[i], &rec.imu).T_map_lidar);
      cpu_ms.push_back(thread_cpu_ms() - c0);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  state.counters["sweeps"] = static_cast<double>(count);
  add_distribution(state, "", ms);
  add_distribution(state, "cpu_", cpu_ms);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(count));
}
BENCHMARK(BM_LidarOdometryNominal)->Arg(300)->Arg(kMaxSweeps)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace deckloc

BENCHMARK_MAIN();
