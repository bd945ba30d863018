#include "firmware_app/can/can_publisher.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "firmware_app/can/pose_angles.hpp"

namespace deckloc::app::can {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// A pose may come a little early against the nominal period (the lidar's stamps jitter); only one
// more than this fraction of a period early counts as above the configured rate.
constexpr double kPosePeriodTolerance = 0.25;

TimeNs period_of(double rate_hz) { return from_seconds(1.0 / rate_hz); }

std::size_t index_in_set(std::uint32_t id) {
  const ConstSpan<MessageSpec> set = message_set();
  for (std::size_t i = 0; i < set.size(); ++i) {
    if (set[i].id == id) return i;
  }
  return 0;
}

TrajectoryStream stream_of(CanPoseStream s) {
  switch (s) {
    case CanPoseStream::kLidar: return TrajectoryStream::kLidar;
    case CanPoseStream::kVisual: return TrajectoryStream::kVisual;
    case CanPoseStream::kPredicted:
      return TrajectoryStream::kPredicted;
    case CanPoseStream::kFused: break;
  }
  return TrajectoryStream::kFused;
}

PoseSource source_of(CanPoseStream s) {
  switch (s) {
    case CanPoseStream::kLidar: return PoseSource::kLidar;
    case CanPoseStream::kVisual: return PoseSource::kVisual;
    case CanPoseStream::kPredicted:
      return PoseSource::kPredicted;
    case CanPoseStream::kFused: break;
  }
  return PoseSource::kFused;
}

EstimatorStateCode code_of(EstimatorState s) {
  switch (s) {
    case EstimatorState::kOk: return EstimatorStateCode::kOk;
    case EstimatorState::kWeak: return EstimatorStateCode::kWeak;
    case EstimatorState::kDegenerate: return EstimatorStateCode::kDegenerate;
    case EstimatorState::kLost: return EstimatorStateCode::kLost;
    case EstimatorState::kPaused: return EstimatorStateCode::kPaused;
  }
  return EstimatorStateCode::kUnknown;
}

// The lidar odometry names its weak axis in its reason: "degenerate along deck <axis>: ...".
DegenerateAxis axis_of(const char* reason) {
  static const char* const kNames[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  const char* p = std::strstr(reason, "along deck ");
  if (p == nullptr) return DegenerateAxis::kNone;
  p += std::strlen("along deck ");
  for (int i = 0; i < 6; ++i) {
    const std::size_t n = std::strlen(kNames[i]);
    if (std::strncmp(p, kNames[i], n) == 0 && (p[n] == ':' || p[n] == ' ' || p[n] == '\0')) {
      return static_cast<DegenerateAxis>(i + 1);
    }
  }
  return DegenerateAxis::kNone;
}

template <typename Enum>
double code(Enum c) { return static_cast<double>(static_cast<int>(c)); }

// What runs in a mode (service_mode.hpp), for the report of an applied DL_ModeRequest.
const char* mode_effect(ServiceMode m) {
  switch (m) {
    case ServiceMode::kStandby: return "the odometries and fusion pause, no pose on CAN";
    case ServiceMode::kLocalize: return "everything runs, the pose goes out; a paused part starts at its latest pose";
    case ServiceMode::kCalibrateOnly: return "everything runs, no pose on CAN";
    case ServiceMode::kMaintenance:
      return "the odometries, fusion and the live calibration pause, no pose on CAN; after it the calibration "
             "starts again from the configured mount";
  }
  return "";
}

}  // namespace

bool CanPublisher::Periodic::due(TimeNs now) {
  if (now < next) return false;
  // Keep the phase; after a stall, resume from now rather than bursting the missed cycles.
  next += period;
  if (next <= now) next = now + period;
  return true;
}

CanPublisher::CanPublisher(const CanConfig& config, const PublisherSetup& setup, hal::CanBus& bus)
    : config_(config),
      setup_(setup),
      bus_(bus),
      stream_(stream_of(config.pose_stream)),
      pose_period_(period_of(config.pose_rate_hz)),
      health_{period_of(config.health_rate_hz), 0},
      calibration_{period_of(config.calibration_rate_hz), 0},
      timing_{period_of(config.timing_rate_hz), 0},
      queues_{period_of(config.queue_rate_hz), 0},
      heartbeat_{period_of(config.heartbeat_rate_hz), 0} {
  const bool enabled[3] = {setup.camera, setup.lidar, setup.imu};
  for (std::size_t i = 0; i < 3; ++i) {
    sensor_state_[i] = SensorStateCode::kUnknown;
    sensor_reason_[i] = enabled[i] ? SensorReasonCode::kNone : SensorReasonCode::kDisabled;
  }
  if (!setup.visual_odometry) vo_state_ = EstimatorStateCode::kDisabled;
  if (!setup.lidar_odometry) lo_state_ = EstimatorStateCode::kDisabled;
}

void CanPublisher::send(MessageId id, const double* values, std::size_t count) {
  const MessageSpec& spec = message(id);
  const EncodedFrame e = encode(spec, ConstSpan<double>(values, count), counters_[index_in_set(spec.id)].next());
  stats_.saturated_signals += static_cast<std::uint64_t>(e.saturated_signals);
  switch (bus_.send(e.frame)) {
    case hal::CanStatus::kOk:
      ++stats_.frames_sent;
      bus_failing_ = false;
      break;
    case hal::CanStatus::kWouldBlock:
      ++stats_.frames_queued;
      break;
    case hal::CanStatus::kNoFrame:
    case hal::CanStatus::kError:
      ++stats_.frames_refused;
      break;
  }
}

void CanPublisher::on_pose(const TrajectorySample& sample) {
  if (sample.stream != stream_) return;
  const TimeNs min_gap = pose_period_ - static_cast<TimeNs>(kPosePeriodTolerance * static_cast<double>(pose_period_));
  if (!pose_goes_out_in(mode_)) {
    ++stats_.poses_withheld;
  } else if (have_sent_pose_ && sample.pose.stamp - last_sent_stamp_ < min_gap) {
    ++stats_.poses_rate_limited;
  } else {
    send_pose_group(sample);
    have_sent_pose_ = true;
    last_sent_stamp_ = sample.pose.stamp;
    ++stats_.poses_published;
  }
  last_pose_ = sample;
  have_pose_ = true;
}

void CanPublisher::send_pose_group(const TrajectorySample& s) {
  const hal::Pose3& pose = s.pose.pose;
  const YawPitchRoll a = yaw_pitch_roll(pose.quaternion_xyzw);
  const bool valid = stream_ == TrajectoryStream::kLidar   ? lo_state_ != EstimatorStateCode::kLost
                     : stream_ == TrajectoryStream::kVisual ? vo_state_ != EstimatorStateCode::kLost
                                                            : true;
  // PoseStamp is the capture time in ms on the service's clock, modulo 2^32 (49.7 days).
  const double stamp_ms = static_cast<double>((s.pose.stamp / kNsPerMillisecond) & 0xFFFFFFFFll);
  send(MessageId::kPoseTime, std::array<double, 3>{stamp_ms, code(source_of(config_.pose_stream)), valid ? 1.0 : 0.0});
  send(MessageId::kPosePosition, std::array<double, 3>{pose.translation[0], pose.translation[1], pose.translation[2]});
  send(MessageId::kPoseAttitude, std::array<double, 3>{a.yaw * kRadToDeg, a.pitch * kRadToDeg, a.roll * kRadToDeg});

  // Velocity from the previous pose of the stream (the one just before, sent or not).
  std::array<double, 4> vel{0, 0, 0, 0};
  if (have_pose_ && s.pose.stamp > last_pose_.pose.stamp) {
    const double dt = to_seconds(s.pose.stamp - last_pose_.pose.stamp);
    const hal::Pose3& prev = last_pose_.pose.pose;
    const YawPitchRoll b = yaw_pitch_roll(prev.quaternion_xyzw);
    vel = {(pose.translation[0] - prev.translation[0]) / dt, (pose.translation[1] - prev.translation[1]) / dt,
           angle_difference(a.yaw, b.yaw) / dt * kRadToDeg, 1.0};
  }
  send(MessageId::kVelocity, vel);

  send_pose_quality(s, valid);
}

// A standard deviation as its signal carries it: the top raw value means "not available", so a
// larger one goes out one step below it (and is counted as saturated).
double CanPublisher::std_dev_for(const SignalSpec& signal, double sigma) {
  const double largest = signal.maximum - signal.factor;
  if (!(sigma <= largest)) {  // NaN and infinity too
    ++stats_.saturated_signals;
    return largest;
  }
  return sigma;
}

// DL_PoseQuality. Fusion's poses (fused and predicted) carry their uncertainty (deck axes) and the
// sensors each rests on: Fused when every sensor the rig has went into it, Degraded when one it has
// was left out or none went in (coasted), SingleSensor when the rig has only the one used. The
// odometries' streams have no absolute covariance: not available, and the one sensor (a fused pose
// without its quality, which fusion always sends, would say NotAvailable).
void CanPublisher::send_pose_quality(const TrajectorySample& s, bool valid) {
  const ConstSpan<SignalSpec> q = message(MessageId::kPoseQuality).fields;
  const double na = q[pose_quality::kStdX].maximum, na_yaw = q[pose_quality::kStdYaw].maximum;
  const bool fusion_stream =
      stream_ == TrajectoryStream::kFused || stream_ == TrajectoryStream::kPredicted;
  if (!fusion_stream || !s.quality.known) {
    const bool camera = stream_ == TrajectoryStream::kVisual,
               lidar = stream_ == TrajectoryStream::kLidar;
    const FusionState state = fusion_stream ? FusionState::kNotAvailable
                              : !valid      ? FusionState::kLost
                                            : FusionState::kSingleSensor;
    send(MessageId::kPoseQuality,
         std::array<double, 6>{na, na, na_yaw, code(state), camera ? 1.0 : 0.0, lidar ? 1.0 : 0.0});
    return;
  }
  const PoseQuality& quality = s.quality;
  const bool camera_missing = setup_.visual_odometry && !quality.camera_used;
  const bool lidar_missing = setup_.lidar_odometry && !quality.lidar_used;
  const int used = (quality.camera_used ? 1 : 0) + (quality.lidar_used ? 1 : 0);
  const FusionState state = quality.coasted || used == 0 || camera_missing || lidar_missing
                                ? FusionState::kDegraded
                            : used == 2 ? FusionState::kFused
                                        : FusionState::kSingleSensor;
  const auto sigma = [](double variance) { return std::sqrt(std::max(0.0, variance)); };
  send(MessageId::kPoseQuality,
       std::array<double, 6>{
           std_dev_for(q[pose_quality::kStdX], sigma(quality.position_covariance[0])),
           std_dev_for(q[pose_quality::kStdY], sigma(quality.position_covariance[3])),
           std_dev_for(q[pose_quality::kStdYaw], sigma(quality.yaw_variance) * kRadToDeg),
           code(state), quality.camera_used ? 1.0 : 0.0, quality.lidar_used ? 1.0 : 0.0});
}

void CanPublisher::on_sensor_health(const HealthSample& h) {
  const std::size_t i = static_cast<std::size_t>(h.sensor);
  if (i >= sensor_state_.size()) return;  // ground truth is not a sensor of the aircraft
  switch (h.state) {
    case SensorState::kOk:
      sensor_state_[i] = SensorStateCode::kOk;
      sensor_reason_[i] = SensorReasonCode::kNone;
      break;
    case SensorState::kError:
      sensor_state_[i] = SensorStateCode::kError;
      sensor_reason_[i] = SensorReasonCode::kReadError;
      break;
    case SensorState::kEnded:
      sensor_state_[i] = SensorStateCode::kEnded;
      sensor_reason_[i] = SensorReasonCode::kEndOfStream;
      break;
  }
}

void CanPublisher::on_estimator_health(const EstimatorHealthSample& h) {
  if (h.estimator == EstimatorId::kVisualOdometry) {
    vo_state_ = code_of(h.state);
  } else {
    lo_state_ = code_of(h.state);
    lo_axis_ = h.state == EstimatorState::kDegenerate ? axis_of(h.reason.c_str()) : DegenerateAxis::kNone;
  }
}

void CanPublisher::send_sensor_health() {
  send(MessageId::kSensorHealth,
       std::array<double, 9>{code(sensor_state_[0]), code(sensor_reason_[0]), code(sensor_state_[1]),
                             code(sensor_reason_[1]), code(sensor_state_[2]), code(sensor_reason_[2]), code(vo_state_),
                             code(lo_state_), code(lo_axis_)});
}

void CanPublisher::on_calibration(const ExtrinsicSample& e) {
  switch (e.status) {
    case CalibrationStatus::kConverging: calibration_state_ = CalibState::kConverging; break;
    case CalibrationStatus::kConverged: calibration_state_ = CalibState::kConverged; break;
    case CalibrationStatus::kTrackingChange: calibration_state_ = CalibState::kTrackingChange; break;
    case CalibrationStatus::kUnobservableAxes: calibration_state_ = CalibState::kUnobservableAxes; break;
  }
  have_calibration_ = true;
  calibration_stamp_ = e.stamp;
}

// The live calibration's latest status, and how old its latest estimate is (data time of its
// newest motion pair to now). Before the first estimate it is converging (collecting motion
// pairs); without the task, not running.
void CanPublisher::send_calibration_status(TimeNs now) {
  const CalibState state = !setup_.calibration ? CalibState::kNotRunning
                           : have_calibration_ ? calibration_state_
                                               : CalibState::kConverging;
  // Without an estimate the age is "not available" (the top value); an age past the signal's
  // range stays one below it.
  const double not_available = message(MessageId::kCalibrationStatus).fields[calibration_status::kExtrinsicAge].maximum;
  double age_s = not_available;
  if (setup_.calibration && have_calibration_) {
    age_s = std::min(std::floor(std::max(0.0, to_seconds(now - calibration_stamp_))), not_available - 1.0);
  }
  send(MessageId::kCalibrationStatus, std::array<double, 2>{code(state), age_s});
}

void CanPublisher::send_task_timing(const ServiceFigures& figures) {
  if (figures.task_count() == 0) return;
  const std::size_t i = next_task_++ % figures.task_count();
  const TaskFigures t = figures.task(i);
  send(MessageId::kTaskTiming, std::array<double, 5>{static_cast<double>(i), t.cpu_mean_ms, t.wall_p99_ms, t.wall_max_ms,
                                                     static_cast<double>(t.deadline_slips)});
}

void CanPublisher::send_queue_drops(const ServiceFigures& figures) {
  const std::size_t n = figures.queue_count() + 1;  // + the CAN transmit queue
  const std::size_t i = next_queue_++ % n;
  QueueFigures q;
  double id = static_cast<double>(i);
  if (i < figures.queue_count()) {
    q = figures.queue(i);
  } else {
    q.dropped = bus_.tx_dropped();
    id = kQueueIdCanTx;
  }
  send(MessageId::kQueueDrops,
       std::array<double, 3>{id, static_cast<double>(q.dropped), static_cast<double>(q.high_water)});
}

void CanPublisher::send_heartbeat(TimeNs now) {
  bool degraded = lo_state_ == EstimatorStateCode::kLost || vo_state_ == EstimatorStateCode::kLost;
  for (SensorStateCode s : sensor_state_) degraded = degraded || s == SensorStateCode::kError;
  const ServiceState state = degraded ? ServiceState::kDegraded : ServiceState::kRunning;
  send(MessageId::kHeartbeat,
       std::array<double, 5>{code(state), code(mode_), to_seconds(now - start_), static_cast<double>(bus_.tx_dropped()),
                             static_cast<double>(std::min<std::uint64_t>(stats_.saturated_signals, 255))});
}

void CanPublisher::tick(TimeNs now, const ServiceFigures& figures) {
  if (!started_) {
    started_ = true;
    start_ = now;
    health_.next = calibration_.next = timing_.next = queues_.next = heartbeat_.next = now;
  }
  bus_.service();
  const std::uint64_t refused_before = stats_.frames_refused;
  if (heartbeat_.due(now)) send_heartbeat(now);
  if (health_.due(now)) send_sensor_health();
  if (timing_.due(now)) send_task_timing(figures);
  if (queues_.due(now)) send_queue_drops(figures);
  if (calibration_.due(now)) send_calibration_status(now);
  if (stats_.frames_refused > refused_before) report_bus_error(now);
  receive_all(now);
}

void CanPublisher::receive_all(TimeNs now) {
  constexpr int kMaxFramesPerTick = 64;  // bounded work per cycle
  for (int n = 0; n < kMaxFramesPerTick; ++n) {
    hal::CanFrame f;
    const hal::CanStatus s = bus_.receive(f);
    if (s == hal::CanStatus::kNoFrame || s == hal::CanStatus::kWouldBlock) return;
    if (s == hal::CanStatus::kError) {
      report_bus_error(now);
      return;
    }
    ++stats_.rx_frames;
    DecodedFrame d;
    const DecodeStatus status = decode(f, d);
    char text[200];
    if (status != DecodeStatus::kOk || d.spec->direction != Direction::kReceive) {
      // Frames of other nodes on a shared bus are not ours to judge; only our ids are checked.
      if (status == DecodeStatus::kUnknownId || (status == DecodeStatus::kOk)) continue;
      ++stats_.rx_rejected;
      std::snprintf(text, sizeof text, "received frame 0x%03X rejected: %s", f.id, to_string(status));
      report(now, true, text);
      continue;
    }
    int skipped = 0;
    const CounterCheck c = rx_monitors_[index_in_set(d.spec->id)].accept(d.counter, &skipped);
    if (c == CounterCheck::kSkipped || c == CounterCheck::kRepeated) ++stats_.rx_counter_gaps;
    const char* counter_note = c == CounterCheck::kRepeated ? " (counter repeated)"
                               : c == CounterCheck::kSkipped ? " (counter skipped)"
                                                             : "";
    // A value outside its signal's DBC range is not applied (a yaw of 200 degrees is not a
    // heading the deck handler meant).
    std::size_t bad = 0;
    for (; bad < d.spec->fields.size(); ++bad) {
      const SignalSpec& sig = d.spec->fields[bad];
      const double half_step = 0.5 * std::abs(sig.factor);
      if (d.values[bad] < sig.minimum - half_step || d.values[bad] > sig.maximum + half_step) break;
    }
    if (bad < d.spec->fields.size()) {
      const SignalSpec& sig = d.spec->fields[bad];
      ++stats_.rx_rejected;
      std::snprintf(text, sizeof text, "received %s rejected: %s = %g outside its range [%g, %g]", d.spec->name, sig.name,
                    d.values[bad], sig.minimum, sig.maximum);
      report(now, true, text);
      continue;
    }
    switch (static_cast<MessageId>(d.spec->id)) {
      case MessageId::kSetInitialPose: {
        DeckCommand cmd;
        cmd.kind = DeckCommand::Kind::kSetInitialPose;
        cmd.received = now;
        cmd.x_m = d.values[set_initial_pose::kX];
        cmd.y_m = d.values[set_initial_pose::kY];
        cmd.yaw_rad = d.values[set_initial_pose::kYaw] / kRadToDeg;
        cmd.parking_spot = static_cast<int>(d.values[set_initial_pose::kParkingSpot]);
        const bool taken = hand_over(cmd);
        std::snprintf(text, sizeof text, "received DL_SetInitialPose x=%.2f m y=%.2f m yaw=%.2f deg spot=%d%s; %s",
                      cmd.x_m, cmd.y_m, d.values[set_initial_pose::kYaw], cmd.parking_spot, counter_note,
                      taken ? "handed to fusion" : "not applied: fusion is off");
        break;
      }
      case MessageId::kReset: {
        // All resets fusion, the odometries and the calibration; each part says what it did.
        const auto target = static_cast<ResetTarget>(d.values[reset::kTarget]);
        const bool all = target == ResetTarget::kAll;
        int used = std::snprintf(text, sizeof text, "received DL_Reset target=%d%s;", static_cast<int>(target),
                                 counter_note);
        const char* separator = " ";
        const auto part = [&](ResetTarget t, DeckCommand::Kind kind, const char* done, const char* name) {
          if (!all && target != t) return;
          const bool taken = hand_over(DeckCommand{kind, now, 0, 0, 0, 0});
          if (used < 0 || static_cast<std::size_t>(used) >= sizeof text) return;
          used += std::snprintf(text + used, sizeof text - static_cast<std::size_t>(used), "%s%s%s", separator,
                                taken ? done : name, taken ? "" : " not applied: off");
          separator = "; ";
        };
        part(ResetTarget::kFusion, DeckCommand::Kind::kResetFusion, "fusion restarts at its latest pose", "fusion");
        part(ResetTarget::kOdometry, DeckCommand::Kind::kResetOdometry, "odometries restart at their latest poses",
             "odometries");
        part(ResetTarget::kCalibration, DeckCommand::Kind::kResetCalibration,
             "calibration restarts from the configured mount", "calibration");
        break;
      }
      case MessageId::kModeRequest: {
        const int mode = static_cast<int>(d.values[mode_request::kMode]);
        const int used = std::snprintf(text, sizeof text, "received DL_ModeRequest mode=%d%s; ", mode, counter_note);
        char* rest = text + std::clamp(used, 0, static_cast<int>(sizeof text) - 1);
        const std::size_t room = sizeof text - static_cast<std::size_t>(rest - text);
        if (mode > static_cast<int>(ModeRequest::kMaintenance)) {
          std::snprintf(rest, room, "not applied: %d is not in the DBC's Mode table (0-3)", mode);
        } else {
          const auto m = static_cast<ServiceMode>(mode);  // ModeRequest's values are ServiceMode's
          DeckCommand command{DeckCommand::Kind::kSetMode, now, 0, 0, 0, 0};
          command.mode = m;
          if (hand_over(command)) {
            mode_ = m;
            // The heartbeat carries the new mode at once, out of its cycle (which restarts from
            // now): a pose group sent under Localize never precedes the heartbeat saying so, and
            // a receiver learns of a pause without waiting a heartbeat period.
            send_heartbeat(now);
            heartbeat_.next = now + heartbeat_.period;
            std::snprintf(rest, room, "now %s (%s)", to_string(m), mode_effect(m));
          } else {
            std::snprintf(rest, room, "not applied: no task takes it");
          }
        }
        break;
      }
      default:
        continue;
    }
    report(now, false, text);
  }
}

void CanPublisher::report_bus_error(TimeNs stamp) {
  if (bus_failing_) return;  // once per episode; the counters carry the rest
  bus_failing_ = true;
  report(stamp, true, bus_.error().c_str());
}

void CanPublisher::report(TimeNs stamp, bool error, const char* text) {
  if (event_count_ == events_.size()) {
    event_head_ = (event_head_ + 1) % events_.size();
    --event_count_;
    ++events_lost_;
  }
  CanEvent& e = events_[(event_head_ + event_count_) % events_.size()];
  e.stamp = stamp;
  e.error = error;
  e.text.assign(text);
  ++event_count_;
}

bool CanPublisher::pop_event(CanEvent& event) {
  if (event_count_ == 0) return false;
  event = events_[event_head_];
  event_head_ = (event_head_ + 1) % events_.size();
  --event_count_;
  return true;
}

}  // namespace deckloc::app::can
