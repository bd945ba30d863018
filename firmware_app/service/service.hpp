#pragma once
// The service: builds the pipeline from a frozen config, starts the static task table, runs until
// the input ends, max_duration_s passes or a stop is requested, drains every queue so nothing
// read is lost, and reports what happened.
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "firmware_app/can/can_output.hpp"
#include "firmware_app/config/config_types.hpp"
#include "firmware_app/runtime/drop_oldest_queue.hpp"
#include "firmware_app/runtime/realtime_thread.hpp"
#include "firmware_app/runtime/task_stats.hpp"
#include "firmware_app/service/acquisition_task.hpp"
#include "firmware_app/service/fusion_summary.hpp"
#include "hal/devices.hpp"

namespace deckloc::app {

struct ThreadReport {
  ThreadConfig config;
  ThreadPlacement placement;
};

struct RunReport {
  AcquisitionResult acquisition;
  std::vector<TaskTimingSummary> tasks;       // by TaskId
  std::vector<QueueCounters> queues;          // camera, lidar, imu, odometry, output, calibration
  std::vector<std::string> queue_names;
  std::vector<ThreadReport> threads;
  std::vector<std::string> warnings;          // scheduling/memory-lock downgrades
  std::vector<std::string> task_errors;       // a task that failed (e.g. a file write error)
  std::uint64_t output_records = 0;
  FusionRunSummary fusion;                    // ran false when fusion is off
  std::optional<can::CanRunSummary> can;      // when can.enabled
  double wall_time_s = 0;
  bool stopped_by_request = false;
  bool drained = true;                        // every queued input was processed
};

// Runs the service on `backend`, writing into `out_dir` (must exist). Throws std::runtime_error
// / std::invalid_argument before any thread starts if the rig does not fit the configuration.
RunReport run_service(const ServiceConfig& cfg, hal::Backend& backend, const std::string& out_dir,
                      const std::atomic<bool>& stop_request);

}  // namespace deckloc::app
