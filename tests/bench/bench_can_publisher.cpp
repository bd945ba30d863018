// CPU cost of the CAN output per pose (the pose group: five frames encoded and handed to the bus)
// and per status cycle, on a bus that only counts frames: the part of the pose-to-bus latency
// that is deckloc's own, apart from the kernel.
#include <benchmark/benchmark.h>

#include <cmath>

#include "firmware_app/can/can_publisher.hpp"

namespace {

using namespace deckloc;
using namespace deckloc::app::can;

class CountingBus final : public hal::CanBus {
 public:
  hal::CanStatus send(const hal::CanFrame& f) override {
    benchmark::DoNotOptimize(f.data[7]);
    ++frames;
    return hal::CanStatus::kOk;
  }
  hal::CanStatus receive(hal::CanFrame&) override { return hal::CanStatus::kNoFrame; }
  const std::string& error() const override { return text; }
  std::uint64_t frames = 0;
  std::string text;
};

class Figures final : public ServiceFigures {
 public:
  std::size_t task_count() const override { return 6; }
  TaskFigures task(std::size_t) const override { return {1, 2, 3, 0}; }
  std::size_t queue_count() const override { return 5; }
  QueueFigures queue(std::size_t) const override { return {0, 1}; }
};

void BM_PoseGroup(benchmark::State& state) {
  CountingBus bus;
  app::CanConfig cfg;
  cfg.pose_stream = app::CanPoseStream::kLidar;
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  app::TrajectorySample s;
  s.stream = app::TrajectoryStream::kLidar;
  s.pose.pose.quaternion_xyzw = {0.01, -0.02, std::sin(0.3), std::cos(0.3)};
  TimeNs t = 0;
  for (auto _ : state) {
    t += 100 * kNsPerMillisecond;
    s.pose.stamp = t;
    s.pose.pose.translation[0] += 0.5;
    pub.on_pose(s);
  }
  state.counters["frames_per_pose"] = static_cast<double>(bus.frames) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PoseGroup);

void BM_StatusCycle(benchmark::State& state) {
  CountingBus bus;
  app::CanConfig cfg;
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  Figures figures;
  TimeNs t = 0;
  for (auto _ : state) {
    t += 100 * kNsPerMillisecond;  // every periodic message due at its 10 Hz or slower rate
    pub.tick(t, figures);
  }
}
BENCHMARK(BM_StatusCycle);

}  // namespace

BENCHMARK_MAIN();
