// The pipeline's accounting under overload in real-time mode: however many entries a full queue
// drops, the in-flight count returns to zero once the consumers are done (the end of a run waits
// on it).
#include <gtest/gtest.h>

#include <thread>

#include "drivers/monotonic_clock.hpp"
#include "firmware_app/service/pipeline.hpp"
#include "firmware_app/service/processing_tasks.hpp"

namespace deckloc::app {
namespace {

TEST(ServicePipeline, RealTimeOverloadDropsButAccountsForEverything) {
  ServiceConfig cfg;
  cfg.loop.mode = LoopMode::kRealTime;
  cfg.sensors.lidar.max_points = 16;
  cfg.sensors.camera.max_width = cfg.sensors.camera.max_height = 16;
  cfg.capacity.lidar_queue = 2;
  cfg.capacity.lidar_scan_pool = 4;
  drivers::MonotonicClock clock;
  Pipeline p(cfg, hal::RigDescription{}, clock);
  std::thread consumer([&] { run_lidar_odometry_task(p); });
  std::atomic<bool> done{false};
  std::thread output([&] {  // drains timing records as the output task would
    OutputRecord r;
    while (!done.load()) {
      while (p.output_queue.pop(r)) p.in_flight.done();
      std::this_thread::yield();
    }
  });
  constexpr int kScans = 50000;
  int sent = 0;
  while (sent < kScans) {
    LidarScanPool::Handle slot = p.scan_pool.try_acquire();
    if (!slot) {
      std::this_thread::yield();
      continue;
    }
    slot->stamp = ++sent;
    p.send(p.lidar_queue, LidarMessage{std::move(slot)}, TaskId::kLidarOdometry);
  }
  EXPECT_TRUE(p.in_flight.wait_idle_for(10 * kNsPerSecond)) << "in flight: " << p.in_flight.count();
  const QueueCounters c = p.lidar_queue.counters();
  EXPECT_EQ(c.pushed, static_cast<std::uint64_t>(kScans));
  EXPECT_EQ(c.popped + c.dropped, static_cast<std::uint64_t>(kScans));
  EXPECT_EQ(p.stats_of(TaskId::kLidarOdometry).summary().activations, c.popped);
  EXPECT_EQ(p.scan_pool.available_approx(), 4u);  // every slot came back
  p.stopping.store(true);
  for (auto& w : p.wakeups) w.post();
  consumer.join();
  done.store(true);
  output.join();
}

}  // namespace
}  // namespace deckloc::app
