#include "firmware_app/commands/metrics_json.hpp"

namespace deckloc::app {
namespace {

nlohmann::json task_to_json(const TaskTimingSummary& t) {
  return {{"name", t.name},
          {"activations", t.activations},
          {"deadline_ms", static_cast<double>(t.deadline_ns) * 1e-6},
          {"deadline_slips", t.deadline_slips},
          {"wall_ms", {{"mean", t.wall_mean_ms}, {"p50", t.wall_p50_ms}, {"p99", t.wall_p99_ms},
                       {"max", t.wall_max_ms}}},
          {"cpu_ms_mean", t.cpu_mean_ms},
          {"cpu_s_total", t.cpu_total_s}};
}

nlohmann::json queue_to_json(const std::string& name, const QueueCounters& q) {
  return {{"name", name},         {"capacity", q.capacity}, {"pushed", q.pushed},
          {"popped", q.popped},   {"dropped", q.dropped},   {"high_water", q.high_water}};
}

// The fusion's counters and, per sensor, the nodes of each verdict (only the verdicts given).
nlohmann::json fusion_to_json(const FusionRunSummary& f) {
  const est::fusion::FusionCounters& c = f.counters;
  nlohmann::json j = {{"nodes", c.nodes},
                      {"coasted_nodes", c.coasted_nodes},
                      {"factors_outside_window", c.factors_outside_window},
                      {"visual_spans_rejected", c.visual_spans_rejected},
                      {"pending_overflow", c.pending_overflow},
                      {"solves_not_converged", c.solves_not_converged},
                      {"restarts", c.restarts},
                      {"camera_mount_steps", c.camera_mount_steps},
                      {"camera_mount_steps_undone", c.camera_mount_steps_undone},
                      {"gyro_factors", c.gyro_factors},
                      {"gyro_intervals_uncovered", c.gyro_intervals_uncovered}};
  nlohmann::json sensors = nlohmann::json::object();
  for (std::size_t s = 0; s < kFusionSensorCount; ++s) {
    nlohmann::json verdicts = nlohmann::json::object();
    for (std::size_t v = 0; v < est::fusion::kSensorVerdictCount; ++v) {
      if (f.verdict_nodes[s][v] > 0) verdicts[fusion_verdict_key(v)] = f.verdict_nodes[s][v];
    }
    sensors[fusion_sensor_key(s)] = {{"excluded_nodes", f.excluded_nodes[s]}, {"verdict_nodes", verdicts}};
  }
  j["sensors"] = sensors;
  return j;
}

}  // namespace

nlohmann::json run_report_to_json(const ServiceConfig& cfg, const std::string& backend_name,
                                  const RunReport& r) {
  nlohmann::json j;
  j["backend"] = backend_name;
  j["config_file"] = cfg.source_file;
  j["mode"] = cfg.loop.mode == LoopMode::kLockStep ? "lockstep" : "realtime";
  j["wall_time_s"] = r.wall_time_s;
  j["data_time_s"] = to_seconds(r.acquisition.last_stamp - r.acquisition.first_stamp);
  j["input_ended"] = r.acquisition.input_ended;
  j["stopped_by_request"] = r.stopped_by_request;
  j["drained"] = r.drained;
  j["output_records"] = r.output_records;
  nlohmann::json sensors = nlohmann::json::object();
  for (std::size_t i = 0; i < r.acquisition.sensors.size(); ++i) {
    const auto& s = r.acquisition.sensors[i];
    sensors[to_string(static_cast<SensorId>(i))] = {{"samples", s.samples},
                                                     {"read_errors", s.read_errors},
                                                     {"pool_exhausted", s.pool_exhausted}};
  }
  j["sensors"] = sensors;
  j["tasks"] = nlohmann::json::array();
  for (const auto& t : r.tasks) j["tasks"].push_back(task_to_json(t));
  j["queues"] = nlohmann::json::array();
  for (std::size_t i = 0; i < r.queues.size(); ++i) j["queues"].push_back(queue_to_json(r.queue_names[i], r.queues[i]));
  j["threads"] = nlohmann::json::array();
  for (const auto& t : r.threads) {
    j["threads"].push_back({{"name", t.config.name}, {"cpu", t.config.cpu}, {"priority", t.config.priority},
                            {"pinned", t.placement.pinned}, {"sched_fifo", t.placement.realtime}});
  }
  if (r.fusion.ran) j["fusion"] = fusion_to_json(r.fusion);
  if (r.can) {
    const can::PublisherStats& c = r.can->publisher;
    j["can"] = {{"frames_sent", c.frames_sent},
                {"frames_queued", c.frames_queued},
                {"frames_refused", c.frames_refused},
                {"tx_dropped", r.can->tx_dropped},
                {"poses_published", c.poses_published},
                {"poses_rate_limited", c.poses_rate_limited},
                {"poses_withheld_by_mode", c.poses_withheld},
                {"saturated_signals", c.saturated_signals},
                {"rx_frames", c.rx_frames},
                {"rx_rejected", c.rx_rejected},
                {"rx_counter_gaps", c.rx_counter_gaps}};
  }
  j["warnings"] = r.warnings;
  j["task_errors"] = r.task_errors;
  return j;
}

}  // namespace deckloc::app
