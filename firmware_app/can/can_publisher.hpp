#pragma once
// Turns the service's output records into deckloc's CAN messages (config/deckloc.dbc) on a
// hal::CanBus, and decodes what arrives. It lives on the output side of the pipeline (the output
// task calls it), because that is where every pose, health and timing record already ends up:
// no second consumer of the records, no extra queue or thread, and CAN stays off the estimation
// threads. The pose group goes out as soon as a new pose of the configured stream arrives (at most
// can.pose_rate_hz, and only in the Localize mode); the status messages are periodic on the loop's
// clock.
#include <array>
#include <cstdint>
#include <functional>
#include <utility>

#include "firmware_app/can/can_codec.hpp"
#include "firmware_app/config/can_config.hpp"
#include "firmware_app/runtime/pipeline_messages.hpp"
#include "hal/devices.hpp"

namespace deckloc::app::can {

struct TaskFigures {
  double cpu_mean_ms = 0, wall_p99_ms = 0, wall_max_ms = 0;
  std::uint64_t deadline_slips = 0;
};
struct QueueFigures {
  std::uint64_t dropped = 0;
  std::uint64_t high_water = 0;
};

// What the publisher reads from the service for DL_TaskTiming and DL_QueueDrops. Task i and
// queue i follow the DBC's TaskId and QueueId tables.
class ServiceFigures {
 public:
  virtual ~ServiceFigures() = default;
  virtual std::size_t task_count() const = 0;
  virtual TaskFigures task(std::size_t i) const = 0;
  virtual std::size_t queue_count() const = 0;  // without the CAN transmit queue (added here)
  virtual QueueFigures queue(std::size_t i) const = 0;
};

// Which parts of the service exist in this run (the others are reported as disabled).
struct PublisherSetup {
  bool camera = false, lidar = false, imu = false;
  bool visual_odometry = false, lidar_odometry = false;
  bool calibration = false;  // the live calibration task runs
};

struct PublisherStats {
  std::uint64_t frames_sent = 0;      // taken by the bus at once
  std::uint64_t frames_queued = 0;    // waiting in the bus's transmit queue
  std::uint64_t frames_refused = 0;   // the bus dropped them (see its error)
  std::uint64_t poses_published = 0;
  std::uint64_t poses_rate_limited = 0;  // newer than 1 / pose_rate_hz after the last one sent
  std::uint64_t poses_withheld = 0;      // not sent: the mode sends none (DL_ModeRequest)
  std::uint64_t saturated_signals = 0;
  std::uint64_t rx_frames = 0, rx_rejected = 0, rx_counter_gaps = 0;
};

// Something the output task should write to health.csv (source "can").
struct CanEvent {
  TimeNs stamp = 0;
  bool error = false;
  FixedText<200> text;
};

class CanPublisher {
 public:
  CanPublisher(const CanConfig& config, const PublisherSetup& setup, hal::CanBus& bus);

  void on_pose(const TrajectorySample& sample);
  void on_sensor_health(const HealthSample& h);
  void on_estimator_health(const EstimatorHealthSample& h);
  // Each estimate the live calibration publishes: its status and data time for DL_CalibrationStatus.
  void on_calibration(const ExtrinsicSample& e);
  // Sends the periodic messages due at `now` (the loop's clock), services the bus, and decodes
  // received frames.
  void tick(TimeNs now, const ServiceFigures& figures);
  // Where received commands that the service applies go (DL_SetInitialPose, DL_Reset,
  // DL_ModeRequest): the tasks that apply them. The sink says whether a task took the command
  // (false: that part of the service is off); without a sink every command is reported as not
  // applied.
  using CommandSink = std::function<bool(const DeckCommand&)>;
  void set_command_sink(CommandSink sink) { command_sink_ = std::move(sink); }
  // Events to report, oldest first; false when there are none.
  bool pop_event(CanEvent& event);

  const PublisherStats& stats() const { return stats_; }

 private:
  struct Periodic {
    TimeNs period = 0;
    TimeNs next = 0;
    bool due(TimeNs now);
  };
  void send(MessageId id, const double* values, std::size_t count);
  template <std::size_t N>
  void send(MessageId id, const std::array<double, N>& values) { send(id, values.data(), N); }
  void send_pose_group(const TrajectorySample& s);
  void send_pose_quality(const TrajectorySample& s, bool valid);
  double std_dev_for(const SignalSpec& signal, double sigma);
  void send_sensor_health();
  void send_calibration_status(TimeNs now);
  void send_task_timing(const ServiceFigures& figures);
  void send_queue_drops(const ServiceFigures& figures);
  void send_heartbeat(TimeNs now);
  void receive_all(TimeNs now);
  void report(TimeNs stamp, bool error, const char* text);
  void report_bus_error(TimeNs stamp);

  const CanConfig& config_;
  const PublisherSetup setup_;
  hal::CanBus& bus_;
  TrajectoryStream stream_;
  std::array<RollingCounter, 16> counters_{};  // by message index in message_set()
  std::array<CounterMonitor, 16> rx_monitors_{};
  TimeNs pose_period_ = 0;
  bool have_pose_ = false;
  TrajectorySample last_pose_{};
  bool have_sent_pose_ = false;
  TimeNs last_sent_stamp_ = 0;
  Periodic health_, calibration_, timing_, queues_, heartbeat_;
  std::size_t next_task_ = 0, next_queue_ = 0;
  bool started_ = false;
  TimeNs start_ = 0;
  std::array<SensorStateCode, 3> sensor_state_{};
  std::array<SensorReasonCode, 3> sensor_reason_{};
  EstimatorStateCode vo_state_ = EstimatorStateCode::kUnknown, lo_state_ = EstimatorStateCode::kUnknown;
  DegenerateAxis lo_axis_ = DegenerateAxis::kNone;
  ServiceMode mode_ = ServiceMode::kLocalize;  // the last mode applied (DL_Heartbeat.Mode)
  bool have_calibration_ = false;             // an estimate has arrived
  CalibState calibration_state_ = CalibState::kConverging;
  TimeNs calibration_stamp_ = 0;
  std::array<CanEvent, 32> events_{};  // ring; the oldest is overwritten and counted
  std::size_t event_head_ = 0, event_count_ = 0;
  std::uint64_t events_lost_ = 0;
  bool bus_failing_ = false;
  PublisherStats stats_;
  // Hands `command` to the sink; whether a task took it.
  bool hand_over(const DeckCommand& command) const { return command_sink_ && command_sink_(command); }
  CommandSink command_sink_;
};

}  // namespace deckloc::app::can
