#pragma once
// The acquisition task: reads the backend's devices in time order into pool buffers and hands
// them to the odometry tasks. In lock-step mode it is also the scheduler: it advances the
// simulated clock to each sample, runs the periodic tasks that fall due on the way, and waits for
// the pipeline to go idle before the next sample. In real-time mode it paces replay by the wall
// clock and never waits for the consumers.
#include <array>
#include <atomic>
#include <cstdint>
#include <optional>

#include "firmware_app/service/pipeline.hpp"

namespace deckloc::app {

struct SensorCounters {
  std::uint64_t samples = 0;     // read and handed on
  std::uint64_t read_errors = 0; // samples the device could not deliver (each one reported)
  std::uint64_t pool_exhausted = 0;
  bool ended = false;
};

struct AcquisitionResult {
  std::array<SensorCounters, 4> sensors{};  // by SensorId
  TimeNs first_stamp = 0, last_stamp = 0;
  bool input_ended = false;  // false when stopped by a signal or max_duration_s
};

class AcquisitionTask {
 public:
  AcquisitionTask(Pipeline& pipeline, hal::Backend& backend, const std::atomic<bool>& stop_request);
  AcquisitionResult run();

 private:
  struct Due {
    SensorId sensor;
    TimeNs at;  // when the sample is available (a lidar scan: its sweep end)
  };
  std::optional<Due> next_due();
  void wait_until_due(TimeNs stamp);
  void run_periodic_tasks_due(TimeNs stamp);
  void read_one(SensorId sensor, TimeNs stamp);
  // Copies the sample into the overlay snapshot when it is the one overlay.png wants.
  void observe_for_overlay(const hal::StereoFrame& frame);
  void observe_for_overlay(const hal::LidarScan& scan);
  template <typename Device, typename Pool, typename Scratch, typename Queue, typename Wrap>
  void read_pooled(SensorId sensor, TimeNs stamp, Device& device, Pool& pool, Scratch& scratch,
                   Queue& queue, TaskId consumer, Wrap wrap);
  void read_camera(TimeNs stamp);
  void read_lidar(TimeNs stamp);
  void read_imu(TimeNs stamp);
  void read_ground_truth(TimeNs stamp);
  void note_sample(SensorId sensor, TimeNs stamp);
  void report_error(SensorId sensor, TimeNs stamp, const std::string& what);
  void report_state(SensorId sensor, TimeNs stamp, SensorState state, const char* reason);
  hal::SampleSource* source_of(SensorId sensor);

  Pipeline& p_;
  hal::Backend& backend_;
  const std::atomic<bool>& stop_request_;
  AcquisitionResult result_;
  bool started_ = false;
  // Real-time pacing: data time `data_origin_` is played at wall time `wall_origin_`.
  std::optional<TimeNs> data_origin_;
  TimeNs wall_origin_ = 0;
  // Lock-step schedule of the periodic tasks, in data time.
  std::array<std::optional<TimeNs>, kTaskCount> next_periodic_{};
  // Last state reported to health.csv per sensor; kEnded doubles as "nothing reported yet".
  std::array<SensorState, 4> state_{SensorState::kEnded, SensorState::kEnded, SensorState::kEnded,
                                    SensorState::kEnded};
  // The samples go to the lidar odometry only when its prediction takes them: otherwise its task
  // would be woken 100 times a second to drop them.
  bool imu_consumed_ = false;
  bool imu_to_fusion_ = false;
  hal::StereoFrame scratch_frame_;  // reads a frame to discard when the pool is exhausted
  hal::LidarScan scratch_scan_;
};

}  // namespace deckloc::app
