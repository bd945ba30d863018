#include "firmware_app/service/acquisition_task.hpp"

#include <cstdio>

#include "firmware_app/runtime/task_stats.hpp"
#include "firmware_app/service/processing_tasks.hpp"

namespace deckloc::app {
namespace {
// Errors are all counted and written to health.csv; only the first few per sensor also go to
// stderr so a corrupt dataset cannot flood the terminal.
constexpr std::uint64_t kErrorsEchoedPerSensor = 5;
constexpr std::array<SensorId, 4> kAllSensors = {SensorId::kCamera, SensorId::kLidar, SensorId::kImu,
                                                 SensorId::kGroundTruth};
}  // namespace

AcquisitionTask::AcquisitionTask(Pipeline& pipeline, hal::Backend& backend,
                                 const std::atomic<bool>& stop_request)
    : p_(pipeline), backend_(backend), stop_request_(stop_request) {
  const auto& cfg = p_.config;
  if (!cfg.sensors.camera.enabled) result_.sensors[0].ended = true;
  if (!cfg.sensors.lidar.enabled) result_.sensors[1].ended = true;
  if (!cfg.sensors.imu.enabled) result_.sensors[2].ended = true;
  imu_consumed_ = imu_aids_lidar_odometry(cfg);
  imu_to_fusion_ = gyro_aids_fusion(cfg);
  const auto pixels = static_cast<std::size_t>(cfg.sensors.camera.max_width) *
                      static_cast<std::size_t>(cfg.sensors.camera.max_height);
  scratch_frame_.left = hal::ImageBuffer(pixels);
  scratch_frame_.right = hal::ImageBuffer(pixels);
  scratch_scan_.reserve(static_cast<std::size_t>(cfg.sensors.lidar.max_points));
}

hal::SampleSource* AcquisitionTask::source_of(SensorId sensor) {
  switch (sensor) {
    case SensorId::kCamera: return backend_.stereo_camera();
    case SensorId::kLidar: return backend_.lidar();
    case SensorId::kImu: return backend_.imu();
    case SensorId::kGroundTruth: return backend_.ground_truth();
  }
  return nullptr;
}

std::optional<AcquisitionTask::Due> AcquisitionTask::next_due() {
  std::optional<Due> best;
  for (SensorId s : kAllSensors) {
    auto& counters = result_.sensors[static_cast<std::size_t>(s)];
    if (counters.ended) continue;
    hal::SampleSource* src = source_of(s);
    // Scheduled when the sample can arrive: a lidar scan at its sweep's end, after its stamp.
    const std::optional<TimeNs> t = src ? src->next_available_time() : std::nullopt;
    if (!t) {
      counters.ended = true;
      report_state(s, result_.last_stamp, SensorState::kEnded,
                   src ? "end of stream" : "not present in this input");
      continue;
    }
    // Ties go to the sensor listed first, so the order is the same on every run.
    if (!best || *t < best->at) best = Due{s, *t};
  }
  return best;
}

void AcquisitionTask::wait_until_due(TimeNs stamp) {
  if (p_.lock_step) {
    p_.clock.sleep_until(stamp);
    return;
  }
  if (!data_origin_) {
    data_origin_ = stamp;
    wall_origin_ = p_.clock.now();
    p_.pacing_data_origin.store(stamp, std::memory_order_relaxed);
    p_.pacing_wall_origin.store(wall_origin_, std::memory_order_relaxed);
    p_.pacing_known.store(true, std::memory_order_release);
  }
  const double speed = p_.config.replay.playback_speed;
  const auto offset = static_cast<TimeNs>(static_cast<double>(stamp - *data_origin_) / speed);
  p_.clock.sleep_until(wall_origin_ + offset);
}

void AcquisitionTask::run_periodic_tasks_due(TimeNs stamp) {
  if (!p_.lock_step) return;  // in real time the periodic tasks keep their own wall-clock period
  for (std::size_t i = 0; i < kTaskCount; ++i) {
    const ThreadConfig& t = p_.thread_table[i];
    // The output task is woken by every record in lock-step (Pipeline::send_output) instead.
    if (t.trigger != TaskTrigger::kPeriodic || i == index_of(TaskId::kOutput)) continue;
    const TimeNs period = from_seconds(t.period_ms * 1e-3);
    if (!next_periodic_[i]) next_periodic_[i] = stamp;
    while (*next_periodic_[i] <= stamp) {
      p_.clock.sleep_until(*next_periodic_[i]);
      p_.in_flight.add();
      p_.wakeups[i].post();
      p_.in_flight.wait_idle();
      *next_periodic_[i] += period;
    }
  }
}

AcquisitionResult AcquisitionTask::run() {
  TaskStats& stats = p_.stats_of(TaskId::kAcquisition);
  const double max_s = p_.config.loop.max_duration_s;
  while (!stop_request_.load(std::memory_order_relaxed) && !p_.in_flight.aborted()) {
    const std::optional<Due> due = next_due();
    if (!due) {
      result_.input_ended = true;
      break;
    }
    if (!started_) {
      result_.first_stamp = due->at;
      started_ = true;
    }
    if (max_s > 0 && to_seconds(due->at - result_.first_stamp) > max_s) break;

    run_periodic_tasks_due(due->at);
    wait_until_due(due->at);
    const TimeNs wall0 = wall_time_ns(), cpu0 = thread_cpu_time_ns();
    read_one(due->sensor, due->at);
    stats.record(wall_time_ns() - wall0, thread_cpu_time_ns() - cpu0);
    result_.last_stamp = due->at;
    if (p_.lock_step) p_.in_flight.wait_idle();
  }
  return result_;
}

void AcquisitionTask::read_one(SensorId sensor, TimeNs stamp) {
  switch (sensor) {
    case SensorId::kCamera: read_camera(stamp); break;
    case SensorId::kLidar: read_lidar(stamp); break;
    case SensorId::kImu: read_imu(stamp); break;
    case SensorId::kGroundTruth: read_ground_truth(stamp); break;
  }
}

// A pooled sample (image pair, scan): read into a pool slot and hand the slot on. When the pool is
// exhausted the sample is still read, into scratch, so the stream advances, and counted as lost.
template <typename Device, typename Pool, typename Scratch, typename Queue, typename Wrap>
void AcquisitionTask::read_pooled(SensorId sensor, TimeNs stamp, Device& device, Pool& pool,
                                  Scratch& scratch, Queue& queue, TaskId consumer, Wrap wrap) {
  auto slot = pool.try_acquire();
  if (!slot) ++result_.sensors[static_cast<std::size_t>(sensor)].pool_exhausted;
  const hal::ReadStatus st = device.read(slot ? *slot : scratch);
  if (st == hal::ReadStatus::kError) return report_error(sensor, stamp, device.error());
  if (st != hal::ReadStatus::kOk || !slot) return;
  note_sample(sensor, stamp);
  observe_for_overlay(*slot);
  p_.send(queue, wrap(std::move(slot)), consumer);
}

void AcquisitionTask::observe_for_overlay(const hal::StereoFrame& frame) { p_.overlay_snapshot.offer_frame(frame); }

void AcquisitionTask::observe_for_overlay(const hal::LidarScan& scan) {
  p_.overlay_snapshot.offer_scan(scan, result_.first_stamp + from_seconds(p_.config.calibration.overlay_at_s));
}

void AcquisitionTask::read_camera(TimeNs stamp) {
  read_pooled(SensorId::kCamera, stamp, *backend_.stereo_camera(), p_.frame_pool, scratch_frame_,
              p_.camera_queue, TaskId::kVisualOdometry,
              [](StereoFramePool::Handle h) { return CameraMessage{std::move(h)}; });
}

void AcquisitionTask::read_lidar(TimeNs stamp) {
  read_pooled(SensorId::kLidar, stamp, *backend_.lidar(), p_.scan_pool, scratch_scan_,
              p_.lidar_queue, TaskId::kLidarOdometry,
              [](LidarScanPool::Handle h) { return LidarMessage{std::move(h)}; });
}

void AcquisitionTask::read_imu(TimeNs stamp) {
  hal::Imu& imu = *backend_.imu();
  hal::ImuSample sample;
  const hal::ReadStatus st = imu.read(sample);
  if (st == hal::ReadStatus::kError) return report_error(SensorId::kImu, stamp, imu.error());
  if (st != hal::ReadStatus::kOk) return;
  note_sample(SensorId::kImu, stamp);
  if (imu_consumed_) p_.send(p_.imu_queue, sample, TaskId::kLidarOdometry);  // its prediction between scans
  if (imu_to_fusion_) p_.send(p_.fusion_imu_queue, sample, TaskId::kFusion);  // the gyro's arbitration
}

void AcquisitionTask::read_ground_truth(TimeNs stamp) {
  hal::GroundTruth& gt = *backend_.ground_truth();
  hal::PoseStamped pose;
  const hal::ReadStatus st = gt.read(pose);
  if (st == hal::ReadStatus::kError) return report_error(SensorId::kGroundTruth, stamp, gt.error());
  if (st != hal::ReadStatus::kOk) return;
  note_sample(SensorId::kGroundTruth, stamp);
  TrajectorySample sample;
  sample.stream = TrajectoryStream::kGroundTruth;
  sample.pose = pose;
  p_.send_output(sample);
}

void AcquisitionTask::note_sample(SensorId sensor, TimeNs stamp) {
  const auto i = static_cast<std::size_t>(sensor);
  ++result_.sensors[i].samples;
  if (state_[i] != SensorState::kOk) {
    report_state(sensor, stamp, SensorState::kOk,
                 state_[i] == SensorState::kError ? "recovered" : "first sample");
  }
}

void AcquisitionTask::report_error(SensorId sensor, TimeNs stamp, const std::string& what) {
  auto& counters = result_.sensors[static_cast<std::size_t>(sensor)];
  ++counters.read_errors;
  if (counters.read_errors <= kErrorsEchoedPerSensor) {
    std::fprintf(stderr, "deckloc: warning: %s: %s\n", to_string(sensor), what.c_str());
  } else if (counters.read_errors == kErrorsEchoedPerSensor + 1) {
    std::fprintf(stderr, "deckloc: warning: %s: further read errors are only in health.csv\n",
                 to_string(sensor));
  }
  report_state(sensor, stamp, SensorState::kError, what.c_str());
}

void AcquisitionTask::report_state(SensorId sensor, TimeNs stamp, SensorState state,
                                   const char* reason) {
  HealthSample h;
  h.stamp = stamp;
  h.sensor = sensor;
  h.state = state;
  h.reason.assign(reason);
  state_[static_cast<std::size_t>(sensor)] = state;
  p_.send_output(h);
}

}  // namespace deckloc::app
