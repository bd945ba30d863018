#include "firmware_app/can/can_output.hpp"

#include <time.h>

#include <cstdio>

#include "drivers/socketcan_bus.hpp"

namespace deckloc::app::can {

// The pipeline's task timing and queue counters, in the order of the DBC's TaskId / QueueId.
class CanOutput::Figures final : public ServiceFigures {
 public:
  explicit Figures(Pipeline& p) : p_(p) {}
  std::size_t task_count() const override { return kTaskCount; }
  TaskFigures task(std::size_t i) const override {
    const TaskTimingSummary s = p_.stats[i]->summary();
    return {s.cpu_mean_ms, s.wall_p99_ms, s.wall_max_ms, s.deadline_slips};
  }
  std::size_t queue_count() const override { return 5; }
  QueueFigures queue(std::size_t i) const override {
    const QueueCounters c = i == 0   ? p_.camera_queue.counters()
                            : i == 1 ? p_.lidar_queue.counters()
                            : i == 2 ? p_.imu_queue.counters()
                            : i == 3 ? p_.odometry_queue.counters()
                                     : p_.output_queue.counters();
    return {c.dropped, c.high_water};
  }

 private:
  Pipeline& p_;
};

namespace {

drivers::SocketCanConfig bus_config(const CanConfig& c) {
  drivers::SocketCanConfig b;
  b.interface = c.interface;
  b.fd = c.fd;
  // Only the messages deckloc receives (0x200-0x2FF); the bus may carry much else.
  b.filters = {{0x200, 0x700}};
  b.tx_queue_capacity = static_cast<std::size_t>(c.tx_queue_frames);
  b.tx_deadline_ns = from_seconds(c.tx_deadline_ms * 1e-3);
  b.reconnect_interval_ns = from_seconds(c.reconnect_interval_ms * 1e-3);
  return b;
}

PublisherSetup setup_of(const ServiceConfig& cfg) {
  PublisherSetup s;
  s.camera = cfg.sensors.camera.enabled;
  s.lidar = cfg.sensors.lidar.enabled;
  s.imu = cfg.sensors.imu.enabled;
  s.visual_odometry = s.camera && cfg.visual_odometry.enabled;
  s.lidar_odometry = s.lidar && cfg.lidar_odometry.enabled;
  s.calibration = cfg.calibration.online;
  return s;
}

}  // namespace

CanOutput::CanOutput(Pipeline& pipeline, Reporter report)
    : p_(pipeline),
      report_(std::move(report)),
      bus_(std::make_unique<drivers::SocketCanBus>(bus_config(pipeline.config.can))),
      figures_(std::make_unique<Figures>(pipeline)),
      publisher_(std::make_unique<CanPublisher>(pipeline.config.can, setup_of(pipeline.config), *bus_)) {
  // Commands flow against the data: the fusion task polls its queue before each message; the
  // odometry and calibration tasks look at their reset counts before each input.
  const ServiceConfig& cfg = pipeline.config;
  const bool fusion = cfg.fusion.enabled;
  const bool odometry = (cfg.visual_odometry.enabled && cfg.sensors.camera.enabled) ||
                        (cfg.lidar_odometry.enabled && cfg.sensors.lidar.enabled);
  const bool calibration = cfg.calibration.online;
  publisher_->set_command_sink([this, fusion, odometry, calibration](const DeckCommand& c) {
    switch (c.kind) {
      case DeckCommand::Kind::kSetInitialPose:
      case DeckCommand::Kind::kResetFusion:
        if (fusion) p_.command_queue.push(c);
        return fusion;
      case DeckCommand::Kind::kResetOdometry:
        if (odometry) p_.odometry_resets.request();
        return odometry;
      case DeckCommand::Kind::kResetCalibration:
        if (calibration) p_.calibration_resets.request();
        return calibration;
      case DeckCommand::Kind::kSetMode:
        p_.mode.set(c.mode);
        return true;
    }
    return false;
  });
  if (!bus_->open()) {
    std::fprintf(stderr, "deckloc: CAN output: %s (retrying every %.0f ms)\n", bus_->error().c_str(),
                 pipeline.config.can.reconnect_interval_ms);
    report_(p_.clock.now(), true, bus_->error().c_str());
  }
}

CanOutput::~CanOutput() = default;

void CanOutput::on_record(const OutputRecord& record) {
  if (const auto* t = std::get_if<TrajectorySample>(&record)) return publisher_->on_pose(*t);
  if (const auto* h = std::get_if<HealthSample>(&record)) return publisher_->on_sensor_health(*h);
  if (const auto* e = std::get_if<EstimatorHealthSample>(&record)) return publisher_->on_estimator_health(*e);
  if (const auto* e = std::get_if<ExtrinsicSample>(&record)) return publisher_->on_calibration(*e);
}

void CanOutput::tick() {
  if (!pacing_reported_ && !p_.lock_step && p_.pacing_known.load(std::memory_order_acquire)) {
    // Bus timestamps (candump, the kernel) are CLOCK_REALTIME; give the pacing in that clock too.
    pacing_reported_ = true;
    timespec real{}, mono{};
    clock_gettime(CLOCK_REALTIME, &real);
    clock_gettime(CLOCK_MONOTONIC, &mono);
    const TimeNs real_minus_mono = (static_cast<TimeNs>(real.tv_sec) - mono.tv_sec) * kNsPerSecond +
                                   (real.tv_nsec - mono.tv_nsec);
    char text[200];
    std::snprintf(text, sizeof text, "real-time pacing: data time %.9f s played at CLOCK_MONOTONIC %.9f s = CLOCK_REALTIME %.9f s",
                  to_seconds(p_.pacing_data_origin.load()), to_seconds(p_.pacing_wall_origin.load()),
                  to_seconds(p_.pacing_wall_origin.load() + real_minus_mono));
    report_(p_.clock.now(), false, text);
  }
  publisher_->tick(p_.clock.now(), *figures_);
  CanEvent e;
  while (publisher_->pop_event(e)) {
    if (e.error) std::fprintf(stderr, "deckloc: CAN: %s\n", e.text.c_str());
    report_(e.stamp, e.error, e.text.c_str());
  }
}

CanRunSummary CanOutput::summary() const {
  CanRunSummary s;
  s.publisher = publisher_->stats();
  s.tx_dropped = bus_->tx_dropped();
  return s;
}

}  // namespace deckloc::app::can
