// The calibration task (declared in processing_tasks.hpp; issue 6, paper §2.1): a periodic,
// low-priority task. Each period it drains the calibration queue (the visual odometry's
// frame-to-frame and the lidar odometry's scan-to-map motions), lets
// est::calib::OnlineHandEyeCalibration pair them in time and solve hand-eye over its sliding
// window, and publishes the tracked estimate: to fusion through the pipeline's seqlock slot, and to
// extrinsic.csv through the output queue.
//
// Mutual information is not run here (yet): on simulated frames its peak was unreliable (from
// starts 10 cm / 3 degrees off, one frame ended within 0.7 cm / 0.09 degrees, two others 1-3
// degrees off; tests/scenario/calibrate_check.cpp), so it would feed the tracker wrong
// measurements in the directions hand-eye cannot check. It was not measured inside the service.
#include "firmware_app/service/processing_tasks.hpp"

#include <cmath>
#include <memory>

#include "estimation/calibration/online_hand_eye_calibration.hpp"
#include "firmware_app/config/transform_config.hpp"
#include "firmware_app/service/task_loop.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::app {
namespace {

namespace ca = est::calib;

constexpr double kDegreesToRadians = 3.14159265358979323846 / 180.0;
constexpr double kNsPerMs = 1e6;

ca::OnlineHandEyeConfig online_config_of(const CalibrationConfig& c) {
  ca::OnlineHandEyeConfig o;
  o.window_pairs = static_cast<std::size_t>(c.window_pairs);
  o.min_new_pairs = static_cast<std::size_t>(c.min_new_pairs);
  o.pairing.min_span_s = c.pair_span_s;
  o.pairing.max_interpolation_gap_s = c.max_interpolation_gap_s;
  o.hand_eye.rotation_sigma_rad = c.rotation_sigma_deg * kDegreesToRadians;
  o.hand_eye.translation_sigma_m = c.translation_sigma_m;
  o.tracker.change_gate_chi2 = c.change_gate_chi2;
  o.tracker.change_confirmations = c.change_confirmations;
  o.recent_change.pairs = static_cast<std::size_t>(c.recent_change_pairs);
  o.recent_change.gate_chi2 = c.recent_change_gate_chi2;
  o.mount_step.gate_rad = c.step_gate_deg * kDegreesToRadians;
  o.mount_step.confirm_pairs = c.step_confirm_pairs;
  o.mount_step_translation_sigma_m = c.step_translation_sigma_m;
  o.mount_step_rotation_sigma_rad = c.step_rotation_sigma_deg * kDegreesToRadians;
  o.unobserved_hold.translation_std_m = c.hold_translation_std_m;
  o.unobserved_hold.rotation_std_rad = c.hold_rotation_std_deg * kDegreesToRadians;
  return o;
}

CalibrationStatus status_of(ca::ExtrinsicStatus s) {
  switch (s) {
    case ca::ExtrinsicStatus::kConverging: return CalibrationStatus::kConverging;
    case ca::ExtrinsicStatus::kConverged: return CalibrationStatus::kConverged;
    case ca::ExtrinsicStatus::kTrackingChange: return CalibrationStatus::kTrackingChange;
    case ca::ExtrinsicStatus::kUnobservableAxes: return CalibrationStatus::kUnobservableAxes;
  }
  return CalibrationStatus::kConverging;
}

class CalibrationRunner {
 public:
  explicit CalibrationRunner(Pipeline& p)
      : p_(p),
        calibration_(sim::isometry_from_pose(to_pose(p.config.sensors.camera.T_body_camera)).inverse() *
                         body_lidar_of(p.config, p.rig),
                     online_config_of(p.config.calibration)),
        resets_(p.calibration_resets),
        maintenance_(p.mode) {}

  // One period: the queued motions into the calibration, then at most one solve. A DL_Reset of
  // the calibration, or the end of a maintenance period, restarts it from the configured mount
  // first (fusion keeps the extrinsic it was last handed until a new estimate converges). In
  // maintenance the queue is drained and nothing is solved.
  TimeNs run_once() {
    const MaintenanceWatch::Step step = maintenance_.next();
    const bool paused = step == MaintenanceWatch::Step::kPaused;
    if (resets_.take() || step == MaintenanceWatch::Step::kRestart) calibration_.restart();
    OdometryMessage m;
    TimeNs newest = 0;
    while (p_.calibration_queue.pop(m)) {
      newest = std::max(newest, m.to_stamp);
      if (paused) continue;
      const bool usable = m.has_motion && m.health == EstimatorState::kOk;
      const Eigen::Isometry3d motion = sim::isometry_from_pose(m.motion);
      if (m.source == OdometryMessage::Source::kVisualFrame) {
        calibration_.add_camera_motion(m.from_stamp, m.to_stamp, motion, usable);
      } else if (m.source == OdometryMessage::Source::kLidarMap) {
        calibration_.add_lidar_motion(m.from_stamp, m.to_stamp, motion, usable);
      }
    }
    if (paused) return newest > 0 ? newest : p_.clock.now();
    const TimeNs cpu0 = thread_cpu_time_ns();
    const std::optional<ca::OnlineHandEyeUpdate> u = calibration_.solve();
    const TimeNs cpu_ns = thread_cpu_time_ns() - cpu0;
    if (u) publish(*u, cpu_ns);
    return newest > 0 ? newest : p_.clock.now();
  }

 private:
  void publish(const ca::OnlineHandEyeUpdate& u, TimeNs cpu_ns) {
    const ca::ExtrinsicEstimate& e = u.state.estimate;
    CalibrationHandoff h;
    h.stamp = u.newest_pair_ns;
    h.T_camera_lidar = sim::pose_from_isometry(e.T_camera_lidar);
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) h.covariance[static_cast<std::size_t>(r * 6 + c)] = e.covariance(r, c);
    }
    h.status = status_of(u.state.status);
    p_.calibration_slot.publish(h);

    ExtrinsicSample s;
    s.stamp = h.stamp;
    s.version = p_.calibration_slot.version();
    s.T_camera_lidar = h.T_camera_lidar;
    s.hand_eye_T_camera_lidar = sim::pose_from_isometry(u.hand_eye.T_camera_lidar);
    for (int i = 0; i < 6; ++i) s.std_dev[static_cast<std::size_t>(i)] = std::sqrt(std::max(0.0, e.covariance(i, i)));
    s.status = h.status;
    s.hand_eye_ok = u.hand_eye.ok();
    s.pairs = static_cast<std::uint32_t>(u.pairs);
    s.changes_detected = static_cast<std::uint32_t>(u.state.changes_detected);
    s.solve_cpu_ms = static_cast<double>(cpu_ns) / kNsPerMs;
    s.recent_change_statistic = u.recent.tested ? u.recent.statistic : -1.0;
    s.held_translation = static_cast<std::uint8_t>(u.held.translation);
    s.held_rotation = static_cast<std::uint8_t>(u.held.rotation);
    p_.send_output(s);
  }

  Pipeline& p_;
  ca::OnlineHandEyeCalibration calibration_;
  ResetWatch resets_;
  MaintenanceWatch maintenance_;
};

}  // namespace

void run_calibration_task(Pipeline& p) {
  // Allocated once, before the first period: the pose histories and the pair window.
  std::unique_ptr<CalibrationRunner> runner;
  if (p.config.calibration.online) runner = std::make_unique<CalibrationRunner>(p);
  run_periodic_task(p, TaskId::kCalibration, [&p, &runner]() { return runner ? runner->run_once() : p.clock.now(); });
}

}  // namespace deckloc::app
