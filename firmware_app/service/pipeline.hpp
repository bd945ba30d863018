#pragma once
// Everything the service's tasks share, allocated once at start-up from the configuration's
// capacities and then never grown: the image and scan pools, the queues between tasks, the
// per-task wake-ups and timing counters.
#include <array>
#include <atomic>
#include <memory>
#include <chrono>
#include <thread>
#include <vector>

#include "firmware_app/config/config_types.hpp"
#include "firmware_app/runtime/drop_oldest_queue.hpp"
#include "firmware_app/runtime/in_flight_tracker.hpp"
#include "firmware_app/runtime/pipeline_messages.hpp"
#include "firmware_app/runtime/reset_requests.hpp"
#include "firmware_app/runtime/seqlock_slot.hpp"
#include "firmware_app/runtime/service_mode.hpp"
#include "firmware_app/runtime/task_stats.hpp"
#include "firmware_app/runtime/task_wakeup.hpp"
#include "firmware_app/service/fusion_summary.hpp"
#include "firmware_app/service/overlay_snapshot.hpp"
#include "hal/clock.hpp"
#include "hal/devices.hpp"

namespace deckloc::app {

// Index of each task; the same order as task_names().
enum class TaskId : std::uint8_t {
  kAcquisition,
  kVisualOdometry,
  kLidarOdometry,
  kFusion,
  kCalibration,
  kOutput,
};
inline constexpr std::size_t kTaskCount = 6;
inline std::size_t index_of(TaskId id) { return static_cast<std::size_t>(id); }

// Throws std::invalid_argument naming the capacity keys when pools are too small for their
// queues (a pool needs one slot per queue entry plus the one being filled and the one being
// processed, or drop-oldest could not free a slot).
void check_pool_capacities(const ServiceConfig& cfg);

struct Pipeline {
  Pipeline(const ServiceConfig& cfg, const hal::RigDescription& rig, hal::Clock& clock);

  const ServiceConfig& config;
  const hal::RigDescription rig;  // what the backend said about the sensors at start-up
  hal::Clock& clock;
  const bool lock_step;

  StereoFramePool frame_pool;
  LidarScanPool scan_pool;
  DropOldestQueue<CameraMessage> camera_queue;
  DropOldestQueue<LidarMessage> lidar_queue;
  DropOldestQueue<hal::ImuSample> imu_queue;
  // The same IMU samples to the fusion task: the gyro that arbitrates when the odometries
  // disagree (fusion.gyro_arbiter). Same capacity as imu_queue.
  DropOldestQueue<hal::ImuSample> fusion_imu_queue;
  DropOldestQueue<OdometryMessage> odometry_queue;
  DropOldestQueue<OutputRecord> output_queue;
  // The odometries' motions to the calibration task (issue 6). Not a wake-up queue: the periodic
  // calibration task drains it each period. Always drop-oldest (counted), in lock-step too: the
  // odometries never wait for calibration, and in lock-step it is drained while the pipeline is
  // idle (the periodic activation), so what is dropped is the same on every run.
  DropOldestQueue<OdometryMessage> calibration_queue;
  // The calibration's latest estimate for fusion: written by the calibration task, read by fusion
  // before each message; the version tells a reader whether there is a new one.
  SeqlockSlot<CalibrationHandoff> calibration_slot;
  // Commands received over CAN (the output task decodes them) for the fusion task, which takes
  // them before each message. Events seconds apart: a few slots; drop-oldest, counted.
  static constexpr std::size_t kCommandQueueCapacity = 8;
  DropOldestQueue<DeckCommand> command_queue;
  // DL_Reset of the odometries (both tasks watch the one count) and of the calibration.
  ResetRequests odometry_resets;
  ResetRequests calibration_resets;
  // DL_ModeRequest: the mode the estimation tasks read before each input (service_mode.hpp).
  ServiceModeSwitch mode;
  OverlaySnapshot overlay_snapshot;
  // Written by the fusion task as it ends, read by the service after joining it.
  FusionRunSummary fusion_summary;

  InFlightTracker in_flight;
  std::array<TaskWakeup, kTaskCount> wakeups;
  std::array<std::unique_ptr<TaskStats>, kTaskCount> stats;
  std::array<ThreadConfig, kTaskCount> thread_table;  // by TaskId
  // The visual odometry's local bundle adjustment, one record per solve (local_ba_task.hpp): not
  // a task of the table but a helper thread the visual odometry task owns.
  TaskStats local_ba_stats{"vo_local_ba", 0};
  std::atomic<bool> stopping{false};
  // Real time: data time pacing_data_origin is played at monotonic time pacing_wall_origin. Set
  // once by the acquisition task (then pacing_known); the CAN output reports it so that a pose's
  // stamp can be related to the time its frame was on the bus.
  std::atomic<TimeNs> pacing_data_origin{0}, pacing_wall_origin{0};
  std::atomic<bool> pacing_known{false};

  // Hands a message to a task's queue and wakes the task. Real time: a full queue drops its
  // oldest entry (counted) and the producer never waits. Lock-step: the producer waits for room
  // instead, because a drop would depend on thread timing and break determinism; data flows one
  // way, so the consumer it waits for never waits for the producer.
  template <typename Queue, typename Message>
  void send(Queue& queue, Message msg, TaskId consumer) {
    in_flight.add();
    if (lock_step) {
      wait_for_room(queue, msg);
    } else if (const std::size_t dropped = queue.push(std::move(msg)); dropped > 0) {
      in_flight.done(static_cast<std::int64_t>(dropped));  // dropped entries left the pipeline
    }
    // The output task is periodic in real time (it drains its queue every period); in lock-step
    // it is woken per record so that the pipeline can go idle.
    if (consumer != TaskId::kOutput || lock_step) wakeups[index_of(consumer)].post();
  }
  void send_output(OutputRecord record) { send(output_queue, std::move(record), TaskId::kOutput); }
  // An odometry's motion to the calibration task, when it runs: never waits, never wakes it.
  void send_to_calibration(const OdometryMessage& msg) {
    if (config.calibration.online) calibration_queue.push(msg);
  }
  // Lock-step only: the consumer is always making progress (threads run with normal scheduling
  // in lock-step, so it gets the CPU); spin briefly, then back off so a wait costs no CPU.
  template <typename Queue, typename Message>
  void wait_for_room(Queue& queue, Message& msg) {
    constexpr int kSpinsBeforeSleeping = 64;
    constexpr auto kBackoff = std::chrono::microseconds(20);
    for (int spins = 0; !queue.try_push(msg); ++spins) {
      if (in_flight.aborted()) return;
      if (spins < kSpinsBeforeSleeping) {
        std::this_thread::yield();
      } else {
        std::this_thread::sleep_for(kBackoff);
      }
    }
  }
  TaskStats& stats_of(TaskId id) { return *stats[index_of(id)]; }
  const ThreadConfig& thread_of(TaskId id) const { return thread_table[index_of(id)]; }
};

}  // namespace deckloc::app
