// What the service's loop costs per message, apart from any estimator: pool slot, queue hand-off
// to another thread, wake-up, timing record and in-flight accounting. Run:
//   build/bin/bench_loop_overhead --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <thread>

#include "drivers/monotonic_clock.hpp"
#include "firmware_app/service/pipeline.hpp"
#include "firmware_app/service/processing_tasks.hpp"

namespace deckloc::app {
namespace {

void BM_QueuePushPopOneThread(benchmark::State& state) {
  DropOldestQueue<CameraMessage> q("bench", 4);
  CameraMessage m;
  for (auto _ : state) {
    q.push(CameraMessage{});
    q.pop(m);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_QueuePushPopOneThread);

void BM_PoolAcquireRelease(benchmark::State& state) {
  LidarScanPool pool(6, [](hal::LidarScan& s) { s.reserve(16); });
  for (auto _ : state) {
    auto h = pool.try_acquire();
    benchmark::DoNotOptimize(h);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PoolAcquireRelease);

ServiceConfig bench_config(LoopMode mode) {
  ServiceConfig cfg;
  cfg.loop.mode = mode;
  cfg.sensors.lidar.max_points = 1000;
  cfg.sensors.camera.max_width = 16;
  cfg.sensors.camera.max_height = 16;
  cfg.capacity.lidar_queue = 16;
  cfg.capacity.lidar_scan_pool = 18;
  cfg.capacity.output_queue = 4096;
  return cfg;
}

// The full path of one scan through the pipeline: acquire a pool slot, hand it to the lidar
// odometry task's thread, wake it, time the activation, emit its timing record, drain it on the
// output side, and wait until the pipeline is idle again (what lock-step does per sample).
void BM_PipelineMessageLockStep(benchmark::State& state) {
  const ServiceConfig cfg = bench_config(LoopMode::kLockStep);
  drivers::MonotonicClock clock;
  Pipeline p(cfg, hal::RigDescription{}, clock);
  std::thread consumer([&] { run_lidar_odometry_task(p); });
  std::thread output([&] {
    OutputRecord r;
    for (;;) {
      p.wakeups[index_of(TaskId::kOutput)].wait();
      while (p.output_queue.pop(r)) p.in_flight.done();
      if (p.stopping.load()) return;
    }
  });
  TimeNs stamp = 0;
  for (auto _ : state) {
    LidarScanPool::Handle slot = p.scan_pool.try_acquire();
    slot->stamp = ++stamp;
    p.send(p.lidar_queue, LidarMessage{std::move(slot)}, TaskId::kLidarOdometry);
    p.in_flight.wait_idle();
  }
  p.stopping.store(true);
  for (auto& w : p.wakeups) w.post();
  consumer.join();
  output.join();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PipelineMessageLockStep)->UseRealTime();

// The same path streaming (real-time mode): the producer does not wait; throughput per message.
void BM_PipelineMessageStreaming(benchmark::State& state) {
  const ServiceConfig cfg = bench_config(LoopMode::kRealTime);
  drivers::MonotonicClock clock;
  Pipeline p(cfg, hal::RigDescription{}, clock);
  std::thread consumer([&] { run_lidar_odometry_task(p); });
  std::thread output([&] {
    OutputRecord r;
    while (!p.stopping.load()) {
      while (p.output_queue.pop(r)) p.in_flight.done();
      std::this_thread::yield();
    }
  });
  TimeNs stamp = 0;
  std::uint64_t waited = 0;
  for (auto _ : state) {
    LidarScanPool::Handle slot = p.scan_pool.try_acquire();
    while (!slot) {  // all slots in flight: the consumer is behind; count and retry
      ++waited;
      std::this_thread::yield();
      slot = p.scan_pool.try_acquire();
    }
    slot->stamp = ++stamp;
    p.send(p.lidar_queue, LidarMessage{std::move(slot)}, TaskId::kLidarOdometry);
  }
  p.in_flight.wait_idle();
  state.counters["dropped"] = static_cast<double>(p.lidar_queue.counters().dropped);
  state.counters["pool_waits"] = static_cast<double>(waited);
  // What the consumer side actually got through: the hand-off cost per delivered message.
  state.counters["delivered_per_s"] = benchmark::Counter(
      static_cast<double>(p.stats_of(TaskId::kLidarOdometry).summary().activations),
      benchmark::Counter::kIsRate);
  p.stopping.store(true);
  for (auto& w : p.wakeups) w.post();
  consumer.join();
  output.join();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PipelineMessageStreaming)->UseRealTime();

}  // namespace
}  // namespace deckloc::app

BENCHMARK_MAIN();
