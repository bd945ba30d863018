#include "firmware_app/service/output_task.hpp"

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <stdexcept>

#include "firmware_app/can/can_output.hpp"
#include "firmware_app/config/transform_config.hpp"
#include "firmware_app/output/pose_uncertainty_csv.hpp"
#include "firmware_app/output/run_report_overlay.hpp"
#include "firmware_app/output/tum_trajectory_io.hpp"
#include "firmware_app/runtime/task_stats.hpp"
#include "firmware_app/service/processing_tasks.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::app {
namespace {

std::ofstream open_csv(const std::string& path, const char* header) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << header << '\n';
  return f;
}


}  // namespace

OutputTask::OutputTask(Pipeline& pipeline, const std::string& out_dir, TrueExtrinsicSource true_extrinsic)
    : p_(pipeline),
      out_dir_(out_dir),
      health_path_(out_dir + "/health.csv"),
      timing_path_(out_dir + "/timing.csv"),
      extrinsic_path_(out_dir + "/extrinsic.csv"),
      true_extrinsic_(std::move(true_extrinsic)) {
  if (p_.config.output.write_groundtruth) {
    groundtruth_ = std::make_unique<TumTrajectoryWriter>(
        out_dir + "/groundtruth.tum", "ground truth T_deck_body from the input (not an estimate)");
  }
  if (p_.config.fusion.enabled) {
    fused_ = std::make_unique<TumTrajectoryWriter>(
        out_dir + "/fused.tum", "fusion (factor graph, issue 7): T_deck_body at each lidar-rate node, "
                                "from fusion.initial_pose");
    fused_uncertainty_ =
        std::make_unique<PoseUncertaintyCsvWriter>(out_dir + "/fused_uncertainty.csv");
  }
  if (p_.config.fusion.enabled && p_.config.visual_odometry.enabled && p_.config.sensors.camera.enabled) {
    predicted_ = std::make_unique<TumTrajectoryWriter>(
        out_dir + "/predicted.tum", "fusion's forward prediction (issue 7): the latest fused node carried forward "
                                    "by the visual increments since, at output.pose_rate_hz");
    predicted_uncertainty_ =
        std::make_unique<PoseUncertaintyCsvWriter>(out_dir + "/predicted_uncertainty.csv");
  }
  if (p_.config.lidar_odometry.enabled && p_.config.sensors.lidar.enabled) {
    lidar_odometry_ = std::make_unique<TumTrajectoryWriter>(
        out_dir + "/lo.tum", "lidar odometry (LOAM, issue 4): T_deck_body at each scan's start, "
                             "from lidar_odometry.initial_pose");
  }
  if (p_.config.visual_odometry.enabled && p_.config.sensors.camera.enabled) {
    visual_odometry_ = std::make_unique<TumTrajectoryWriter>(
        out_dir + "/vo.tum", "visual odometry (stereo ORB, issue 5): T_deck_body at each frame, "
                             "from visual_odometry.initial_pose");
  }
  health_csv_ = open_csv(health_path_, "stamp_s,sensor,state,reason");
  timing_csv_ = open_csv(timing_path_, "task,data_stamp_s,wall_ms,cpu_ms,deadline_slip");
  if (p_.config.calibration.online) {
    // The columns run_report_inputs.hpp reads (stamp_s, the pose, true_* when known), then the
    // calibration's own: status, slot version, window size, whether the solve succeeded, changes
    // detected, the tracked standard deviations, the solve's CPU time, the newest pairs' change
    // statistic (blank when not tested), the translation and rotation directions held as
    // unobserved, and the window's raw hand-eye solve (he_*, before the tracker's gate and
    // smoothing).
    const std::string header =
        std::string("stamp_s,tx,ty,tz,qx,qy,qz,qw,status,version,pairs,hand_eye_ok,") +
        "changes_detected,std_tx_m,std_ty_m,std_tz_m,std_rx_rad,std_ry_rad,std_rz_rad," +
        "solve_cpu_ms,recent_change_statistic,held_translation,held_rotation," +
        "he_tx,he_ty,he_tz,he_qx,he_qy,he_qz,he_qw" +
        (true_extrinsic_ ? ",true_tx,true_ty,true_tz,true_qx,true_qy,true_qz,true_qw" : "");
    extrinsic_csv_ = open_csv(extrinsic_path_, header.c_str());
  }
  health_csv_ << std::fixed << std::setprecision(9);
  timing_csv_ << std::fixed;
  if (p_.config.can.enabled) {
    can_ = std::make_unique<can::CanOutput>(p_, [this](TimeNs stamp, bool error, const char* text) {
      write_health_row(stamp, "can", error ? "error" : "ok", text);
    });
  }
}

OutputTask::~OutputTask() = default;

std::optional<can::CanRunSummary> OutputTask::can_summary() const {
  if (!can_) return std::nullopt;
  return can_->summary();
}

void OutputTask::run() {
  TaskWakeup& wakeup = p_.wakeups[index_of(TaskId::kOutput)];
  TaskStats& stats = p_.stats_of(TaskId::kOutput);
  const TimeNs period = from_seconds(p_.thread_of(TaskId::kOutput).period_ms * 1e-3);
  TimeNs next = wall_time_ns() + period;
  for (;;) {
    if (p_.lock_step) {
      wakeup.wait();
    } else {
      wakeup.wait_until(next);
      next += period;
      if (next < wall_time_ns()) next = wall_time_ns() + period;
    }
    const TimeNs wall0 = wall_time_ns(), cpu0 = thread_cpu_time_ns();
    drain();
    if (can_) can_->tick();
    stats.record(wall_time_ns() - wall0, thread_cpu_time_ns() - cpu0);
    if (p_.stopping.load(std::memory_order_acquire)) {
      drain();
      if (can_) can_->tick();
      write_overlay();
      flush();
      return;
    }
  }
}

void OutputTask::drain() {
  OutputRecord record;
  while (p_.output_queue.pop(record)) {
    write(record);
    if (can_) can_->on_record(record);
    ++records_written_;
    p_.in_flight.done();
  }
}

void OutputTask::write(const OutputRecord& record) {
  if (const auto* t = std::get_if<TrajectorySample>(&record)) return write_trajectory(*t);
  if (const auto* h = std::get_if<HealthSample>(&record)) return write_health(*h);
  if (const auto* m = std::get_if<TimingSample>(&record)) return write_timing(*m);
  if (const auto* e = std::get_if<EstimatorHealthSample>(&record)) return write_estimator_health(*e);
  if (const auto* f = std::get_if<FusionHealthSample>(&record)) return write_fusion_health(*f);
  if (const auto* e = std::get_if<ExtrinsicSample>(&record)) return write_extrinsic(*e);
}

// health.csv: the live calibration's status when it changes (extrinsic.csv has every estimate), in
// the health vocabulary: converged is ok, converging and tracking a change are weak, axes the
// motions leave unobserved are degenerate; the reason names the status and the uncertainty.
void OutputTask::write_calibration_health(const ExtrinsicSample& e) {
  if (last_calibration_status_ == e.status) return;
  last_calibration_status_ = e.status;
  const char* state = e.status == CalibrationStatus::kConverged          ? "ok"
                      : e.status == CalibrationStatus::kUnobservableAxes ? "degenerate"
                                                                         : "weak";
  constexpr double kCm = 100.0, kDeg = 180.0 / 3.14159265358979323846;
  char text[224];
  std::snprintf(
      text, sizeof text,
      "%s: %u motion pairs, 1-sigma %.1f/%.1f/%.1f cm %.2f/%.2f/%.2f deg (camera x/y/z), "
      "%u changes detected, held as unobserved: %d translation and %d rotation directions",
      to_string(e.status), e.pairs, kCm * e.std_dev[0], kCm * e.std_dev[1], kCm * e.std_dev[2],
      kDeg * e.std_dev[3], kDeg * e.std_dev[4], kDeg * e.std_dev[5], e.changes_detected,
      static_cast<int>(e.held_translation), static_cast<int>(e.held_rotation));
  write_health_row(e.stamp, "calibration", state, text);
}

void OutputTask::write_extrinsic(const ExtrinsicSample& e) {
  write_calibration_health(e);
  if (!extrinsic_csv_.is_open()) return;
  last_stamp_ = std::max(last_stamp_, e.stamp);
  auto& f = extrinsic_csv_;
  const hal::Pose3& T = e.T_camera_lidar;
  f << std::setprecision(9) << to_seconds(e.stamp) << std::setprecision(7);
  for (double v : T.translation) f << ',' << v;
  for (double v : T.quaternion_xyzw) f << ',' << v;
  f << ',' << to_string(e.status) << ',' << e.version << ',' << e.pairs << ',' << (e.hand_eye_ok ? 1 : 0) << ','
    << e.changes_detected;
  for (double v : e.std_dev) f << ',' << v;
  f << ',' << std::setprecision(4) << e.solve_cpu_ms << ',';
  if (e.recent_change_statistic >= 0.0) f << e.recent_change_statistic;
  f << ',' << static_cast<int>(e.held_translation) << ',' << static_cast<int>(e.held_rotation);
  f << std::setprecision(7);
  for (double v : e.hand_eye_T_camera_lidar.translation) f << ',' << v;
  for (double v : e.hand_eye_T_camera_lidar.quaternion_xyzw) f << ',' << v;
  if (true_extrinsic_) {
    const std::optional<hal::Pose3> truth = true_extrinsic_(e.stamp);
    if (truth) {
      for (double v : truth->translation) f << ',' << v;
      for (double v : truth->quaternion_xyzw) f << ',' << v;
    } else {
      f << ",,,,,,,";
    }
  }
  f << '\n';
}

// overlay.png: the snapshot's scan on its camera frame through the latest estimate (the configured
// extrinsic when calibration published none). A failure is reported, never fatal.
void OutputTask::write_overlay() {
  const auto& c = p_.config;
  if (!c.calibration.write_overlay || !c.sensors.camera.enabled || !c.sensors.lidar.enabled || !p_.rig.camera ||
      !p_.rig.lidar) {
    return;
  }
  if (!p_.overlay_snapshot.ready()) {
    write_health_row(last_stamp_, "calibration", "warning",
                     "no overlay.png: the run ended before a scan at calibration.overlay_at_s and its camera frame");
    return;
  }
  CalibrationHandoff h;
  Eigen::Isometry3d T_camera_lidar =
      sim::isometry_from_pose(to_pose(p_.config.sensors.camera.T_body_camera)).inverse() *
      body_lidar_of(p_.config, p_.rig);
  if (p_.calibration_slot.read(h) > 0) T_camera_lidar = sim::isometry_from_pose(h.T_camera_lidar);
  const std::string error = write_lidar_camera_overlay(out_dir_ + "/overlay.png", p_.overlay_snapshot.image(),
                                                       *p_.rig.camera, p_.overlay_snapshot.scan(), T_camera_lidar);
  if (!error.empty()) {
    std::fprintf(stderr, "deckloc: warning: %s\n", error.c_str());
    write_health_row(last_stamp_, "calibration", "error", error.c_str());
  }
}

void OutputTask::write_trajectory(const TrajectorySample& s) {
  if (s.stream == TrajectoryStream::kGroundTruth && groundtruth_) {
    groundtruth_->append(est::TimedPose{to_seconds(s.pose.stamp), sim::isometry_from_pose(s.pose.pose)});
  } else if (s.stream == TrajectoryStream::kFused && fused_) {
    fused_->append(est::TimedPose{to_seconds(s.pose.stamp), sim::isometry_from_pose(s.pose.pose)});
    fused_uncertainty_->append(s.pose.stamp, s.quality);
  } else if (s.stream == TrajectoryStream::kPredicted && predicted_) {
    predicted_->append(est::TimedPose{to_seconds(s.pose.stamp), sim::isometry_from_pose(s.pose.pose)});
    predicted_uncertainty_->append(s.pose.stamp, s.quality);
  } else if (s.stream == TrajectoryStream::kVisual && visual_odometry_) {
    visual_odometry_->append(est::TimedPose{to_seconds(s.pose.stamp), sim::isometry_from_pose(s.pose.pose)});
  } else if (s.stream == TrajectoryStream::kLidar && lidar_odometry_) {
    lidar_odometry_->append(est::TimedPose{to_seconds(s.pose.stamp), sim::isometry_from_pose(s.pose.pose)});
  }
}

void OutputTask::write_health(const HealthSample& h) {
  write_health_row(h.stamp, to_string(h.sensor), to_string(h.state), h.reason.c_str());
}

void OutputTask::write_estimator_health(const EstimatorHealthSample& h) {
  write_health_row(h.stamp, to_string(h.estimator), to_string(h.state), h.reason.c_str());
}

void OutputTask::write_fusion_health(const FusionHealthSample& h) {
  write_health_row(h.stamp, "fusion", to_string(h.state), h.reason.c_str());
}

void OutputTask::write_health_row(TimeNs stamp, const char* source, const char* state, const char* text) {
  // Reasons are free text from drivers: keep the CSV parseable by quoting and doubling quotes.
  std::string reason = text;
  for (std::size_t i = 0; (i = reason.find('"', i)) != std::string::npos; i += 2) reason.insert(i, 1, '"');
  health_csv_ << to_seconds(stamp) << ',' << source << ',' << state << ",\"" << reason << "\"\n";
}

void OutputTask::write_timing(const TimingSample& t) {
  constexpr double kNsPerMs = 1e6;
  timing_csv_ << task_names()[t.task] << ',' << std::setprecision(9) << to_seconds(t.data_stamp)
              << ',' << std::setprecision(4) << static_cast<double>(t.wall_ns) / kNsPerMs << ','
              << static_cast<double>(t.cpu_ns) / kNsPerMs << ',' << (t.slipped ? 1 : 0) << '\n';
}

void OutputTask::flush() {
  if (groundtruth_) groundtruth_->close();
  if (fused_) fused_->close();
  if (predicted_) predicted_->close();
  if (fused_uncertainty_) fused_uncertainty_->close();
  if (predicted_uncertainty_) predicted_uncertainty_->close();
  if (visual_odometry_) visual_odometry_->close();
  if (lidar_odometry_) lidar_odometry_->close();
  health_csv_.flush();
  timing_csv_.flush();
  if (extrinsic_csv_.is_open()) {
    extrinsic_csv_.flush();
    if (!extrinsic_csv_) throw std::runtime_error(extrinsic_path_ + ": write failed");
  }
  if (!health_csv_) throw std::runtime_error(health_path_ + ": write failed");
  if (!timing_csv_) throw std::runtime_error(timing_path_ + ": write failed");
}

}  // namespace deckloc::app
