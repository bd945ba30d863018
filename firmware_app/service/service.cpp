#include "firmware_app/service/service.hpp"

#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <opencv2/core/utility.hpp>

#include "drivers/monotonic_clock.hpp"
#include "firmware_app/runtime/stepped_clock.hpp"
#include "firmware_app/service/output_task.hpp"
#include "firmware_app/service/processing_tasks.hpp"
#include "sim_hal/sim_backend/sim_backend.hpp"

namespace deckloc::app {
namespace {

// How long the end of a run waits for the pipeline to drain before giving up and reporting it.
constexpr TimeNs kDrainTimeoutNs = 60 * kNsPerSecond;

void check_rig_fits(const ServiceConfig& cfg, const hal::RigDescription& rig) {
  if (cfg.sensors.camera.enabled && rig.camera) {
    const auto& c = *rig.camera;
    if (c.width > cfg.sensors.camera.max_width || c.height > cfg.sensors.camera.max_height) {
      throw std::invalid_argument(
          "the input's images are " + std::to_string(c.width) + "x" + std::to_string(c.height) +
          " but the image pools are sized for sensors.camera.max_width x max_height = " +
          std::to_string(cfg.sensors.camera.max_width) + "x" +
          std::to_string(cfg.sensors.camera.max_height) + "; raise them in the config");
    }
  }
}

// Runs a task body, turning an exception into a reported error instead of std::terminate.
// A failed task also aborts the in-flight count, so nobody waits for it forever.
class TaskErrors {
 public:
  explicit TaskErrors(InFlightTracker& in_flight) : in_flight_(in_flight) {}
  std::function<void()> guard(const char* name, std::function<void()> body) {
    return [this, name, body = std::move(body)] {
      try {
        body();
      } catch (const std::exception& e) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          errors_.push_back(std::string(name) + ": " + e.what());
        }
        in_flight_.abort();
      }
    };
  }
  std::vector<std::string> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    return errors_;
  }

 private:
  InFlightTracker& in_flight_;
  std::mutex mutex_;
  std::vector<std::string> errors_;
};

}  // namespace

RunReport run_service(const ServiceConfig& cfg, hal::Backend& backend, const std::string& out_dir,
                      const std::atomic<bool>& stop_request) {
  check_pool_capacities(cfg);
  const hal::RigDescription rig = backend.rig();
  check_rig_fits(cfg, rig);

  std::unique_ptr<hal::Clock> clock;
  if (cfg.loop.mode == LoopMode::kLockStep) {
    clock = std::make_unique<SteppedClock>();
  } else {
    clock = std::make_unique<drivers::MonotonicClock>();
  }
  Pipeline p(cfg, rig, *clock);
  // The service's threads are the task table's. OpenCV's own worker pool would add threads
  // outside it that compete with the pinned tasks on two cores; measured at 1080p
  // (bench_visual_odometry) it cut the visual odometry's wall time per pair by 1.2-1.7 ms and
  // cost 1.0-1.4 ms more CPU. Off: every OpenCV call runs on the task that makes it.
  cv::setNumThreads(1);
  // The simulator knows the true extrinsic over time (mount shifts included): extrinsic.csv's
  // true_* columns. Evaluation only: no estimator sees it.
  TrueExtrinsicSource true_extrinsic;
  if (const auto* sim_backend = dynamic_cast<const sim::SimBackend*>(&backend)) {
    true_extrinsic = [sim_backend](TimeNs t) -> std::optional<hal::Pose3> { return sim_backend->true_T_camera_lidar(t); };
  }
  OutputTask output(p, out_dir, std::move(true_extrinsic));
  AcquisitionTask acquisition(p, backend, stop_request);

  RunReport report;
  if (cfg.loop.lock_memory) {
    const std::string w = lock_process_memory();
    if (!w.empty()) report.warnings.push_back(w);
  }

  TaskErrors errors(p.in_flight);
  const TimeNs wall_start = wall_time_ns();
  std::vector<std::thread> threads;
  const std::array<std::pair<TaskId, std::function<void()>>, kTaskCount - 1> consumers = {{
      {TaskId::kVisualOdometry, [&] { run_visual_odometry_task(p); }},
      {TaskId::kLidarOdometry, [&] { run_lidar_odometry_task(p); }},
      {TaskId::kFusion, [&] { run_fusion_task(p); }},
      {TaskId::kCalibration, [&] { run_calibration_task(p); }},
      {TaskId::kOutput, [&] { output.run(); }},
  }};
  auto start = [&](TaskId id, std::function<void()> body) {
    ThreadReport tr{p.thread_of(id), {}};
    // Lock-step runs on simulated time, where producers wait for consumers: a SCHED_FIFO
    // producer waiting on a lower-priority consumer pinned to its CPU would starve it forever.
    // Priorities are a real-time matter, so lock-step uses normal scheduling (pinning stays,
    // unless loop.pin_threads is off).
    if (p.lock_step) tr.config.priority = 0;
    if (!p.config.loop.pin_threads) tr.config.cpu = -1;
    threads.push_back(start_task_thread(tr.config, errors.guard(task_names()[index_of(id)].c_str(),
                                                                std::move(body)),
                                        &tr.placement));
    if (!tr.placement.warning.empty()) {
      report.warnings.push_back("thread " + tr.config.name + ": " + tr.placement.warning);
    }
    report.threads.push_back(tr);
  };
  for (const auto& [id, body] : consumers) start(id, body);
  start(TaskId::kAcquisition, [&] { report.acquisition = acquisition.run(); });

  threads.back().join();  // acquisition: the input ended, max duration, or a stop request
  threads.pop_back();
  report.stopped_by_request = stop_request.load();
  report.drained = p.in_flight.wait_idle_for(kDrainTimeoutNs);
  p.stopping.store(true, std::memory_order_release);
  for (auto& w : p.wakeups) w.post();
  for (auto& t : threads) t.join();
  report.wall_time_s = to_seconds(wall_time_ns() - wall_start);

  for (std::size_t i = 0; i < kTaskCount; ++i) report.tasks.push_back(p.stats[i]->summary());
  report.tasks.push_back(p.local_ba_stats.summary());
  report.queues = {p.camera_queue.counters(), p.lidar_queue.counters(), p.imu_queue.counters(),
                   p.odometry_queue.counters(), p.output_queue.counters(), p.calibration_queue.counters(),
                   p.command_queue.counters(), p.fusion_imu_queue.counters()};
  report.queue_names = {p.camera_queue.name(), p.lidar_queue.name(), p.imu_queue.name(),
                        p.odometry_queue.name(), p.output_queue.name(), p.calibration_queue.name(),
                        p.command_queue.name(), p.fusion_imu_queue.name()};
  report.output_records = output.records_written();
  report.fusion = p.fusion_summary;
  report.can = output.can_summary();
  report.task_errors = errors.take();
  return report;
}

}  // namespace deckloc::app
