// The visual odometry task (declared in processing_tasks.hpp): stereo frames from the camera
// queue through est::vo::VisualOdometry; frame-to-frame and keyframe motions with covariance to
// fusion (with the health of each; a health report alone when tracking is lost), T_deck_body to
// vo.tum, health changes (ok / weak / lost with the reason) to health.csv.
// The local bundle adjustment (eq. 12) after each keyframe runs in its own task (local_ba_task.hpp)
// or, with visual_odometry.bundle_adjustment.mode: inline, here after the keyframe's frame.
#include "firmware_app/service/processing_tasks.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "estimation/visual_odometry/local_bundle_adjustment.hpp"
#include "estimation/visual_odometry/visual_odometry.hpp"
#include "firmware_app/config/transform_config.hpp"
#include "firmware_app/service/local_ba_task.hpp"
#include "firmware_app/service/task_loop.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::app {
namespace {

est::vo::StereoIntrinsics intrinsics_of(const hal::CameraInfo& c) {
  est::vo::StereoIntrinsics K;
  K.fx = c.fx;
  K.fy = c.fy;
  K.cx = c.cx;
  K.cy = c.cy;
  K.baseline_m = c.baseline_m;
  return K;
}

// The motion covariance as fusion takes it: (translation, rotation), while the visual odometry
// reports [rotation; translation] (right perturbation of T_prev_curr).
void copy_covariance_translation_first(const Eigen::Matrix<double, 6, 6>& rot_first,
                                       std::array<double, 36>& out) {
  const int from[6] = {3, 4, 5, 0, 1, 2};
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) out[static_cast<std::size_t>(r * 6 + c)] = rot_first(from[r], from[c]);
  }
}

EstimatorState state_of(est::vo::TrackingHealth h) {
  switch (h) {
    case est::vo::TrackingHealth::kOk: return EstimatorState::kOk;
    case est::vo::TrackingHealth::kWeak: return EstimatorState::kWeak;
    case est::vo::TrackingHealth::kLost: return EstimatorState::kLost;
  }
  return EstimatorState::kLost;
}

class VisualOdometryRunner {
 public:
  VisualOdometryRunner(Pipeline& p, const hal::CameraInfo& camera)
      : p_(p),
        odometry_(intrinsics_of(camera)),
        T_body_camera_(sim::isometry_from_pose(to_pose(p.config.sensors.camera.T_body_camera))),
        T_deck_world_(sim::isometry_from_pose(to_pose(p.config.visual_odometry.initial_pose)) * T_body_camera_),
        resets_(p.odometry_resets),
        pause_(p.mode) {
    BundleAdjustmentTaskConfig ba = p.config.visual_odometry.bundle_adjustment;
    if (!p.config.loop.pin_threads) ba.cpu = -1;
    if (ba.mode == BundleAdjustmentMode::kThread) {
      ba_task_ = std::make_unique<LocalBaTask>(ba, p.lock_step, odometry_.config().local_ba, p.local_ba_stats);
      if (!ba_task_->placement().warning.empty())
        std::fprintf(stderr, "thread local_bundle_adjustment: %s\n", ba_task_->placement().warning.c_str());
    }
  }

  void process(const hal::StereoFrame& frame) {
    const est::vo::StereoFrameView view = est::vo::StereoFrameView::wrap(
        frame.left.data(), frame.right.data(), frame.left.width(), frame.left.height(),
        frame.left.width(), to_seconds(frame.stamp));
    // Real time: a finished BA is applied at the first frame that finds it (never waiting).
    if (ba_task_ && !p_.lock_step) apply(ba_task_->take_ready());
    // After a pause the first frame starts a new map at the pose before it (how far the aircraft
    // moved meanwhile was not followed; fusion starts a new window then too).
    const auto resume = [this] {
      odometry_.reset_to(last_T_w_c_);
      last_motion_ = Eigen::Isometry3d::Identity();
      reported_ = false;
    };
    if (!follow_mode_for_odometry(p_, pause_, resets_, EstimatorId::kVisualOdometry, frame.stamp, "frame",
                                  resume)) {
      return;
    }
    if (resets_.take()) restart(frame.stamp);
    const est::vo::VoFrameResult r = odometry_.process(view);
    last_T_w_c_ = r.T_w_c;
    last_motion_ = r.health == est::vo::TrackingHealth::kLost ? Eigen::Isometry3d::Identity() : r.T_prev_curr;
    ba_wanted_ = ba_wanted_ || r.keyframe_inserted;
    if (ba_wanted_) bundle_adjust();
    staged_count_ = 0;
    const bool tracked = r.health != est::vo::TrackingHealth::kLost && r.covariance.trace() > 0.0;
    // The motion starts at the last frame that moved the odometry, which after a frozen or
    // textureless stretch is not the previous frame.
    if (tracked) {
      stage(OdometryMessage::Source::kVisualFrame, from_seconds(r.prev_stamp_s), frame.stamp, r.T_prev_curr,
            r.covariance);
      staged_[0].health = state_of(r.health);
    } else {
      // Fusion hears of the loss at once: a health report without a motion.
      OdometryMessage& m = staged_[staged_count_++];
      m = OdometryMessage{};
      m.source = OdometryMessage::Source::kVisualFrame;
      m.from_stamp = m.to_stamp = frame.stamp;
      m.has_motion = false;
      m.health = EstimatorState::kLost;
    }

    TrajectorySample pose;
    pose.stream = TrajectoryStream::kVisual;
    pose.pose.stamp = frame.stamp;
    pose.pose.pose = sim::pose_from_isometry(T_deck_world_ * r.T_w_c * T_body_camera_.inverse());
    p_.send_output(pose);
    publish_health(frame.stamp, r);
  }

  // Hands the staged motion to fusion after the activation was timed (see run_queue_task).
  void publish_staged() {
    for (std::size_t i = 0; i < staged_count_; ++i) {
      p_.send(p_.odometry_queue, staged_[i], TaskId::kFusion);
      p_.send_to_calibration(staged_[i]);  // losses too: they break the camera's chain there
    }
    staged_count_ = 0;
  }

 private:
  // A new keyframe wants a BA of the window. Inline: solved here. Thread: lock-step first takes
  // the previous keyframe's result (waiting for it: simulated time does not pass meanwhile), so
  // every result lands at the same frame in every run; real time submits as soon as the BA task
  // is idle (at this keyframe or a later frame), never waiting. Either way a problem is taken
  // only after the previous result was applied, so it is computed on the current map version.
  void bundle_adjust() {
    if (ba_task_ && p_.lock_step) apply(ba_task_->take_blocking());
    if (ba_task_ && !ba_task_->idle()) return;
    ba_wanted_ = false;
    est::vo::LocalBaProblem problem = odometry_.local_ba_problem();
    if (problem.keyframes.size() < 2) return;  // a new map's first keyframe: nothing to adjust
    if (ba_task_) {
      ba_task_->submit(std::move(problem));
      return;
    }
    const TimeNs wall0 = wall_time_ns(), cpu0 = thread_cpu_time_ns();
    const est::vo::LocalBaResult result = est::vo::solve_local_ba(problem, odometry_.config().local_ba);
    p_.local_ba_stats.record(wall_time_ns() - wall0, thread_cpu_time_ns() - cpu0);
    apply(result);
  }

  void apply(const std::optional<est::vo::LocalBaResult>& result) {
    if (result) odometry_.apply_local_ba(*result);
  }

  void stage(OdometryMessage::Source source, TimeNs from, TimeNs to, const Eigen::Isometry3d& motion,
             const Eigen::Matrix<double, 6, 6>& covariance) {
    OdometryMessage& m = staged_[staged_count_++];
    m = OdometryMessage{};
    m.source = source;
    m.from_stamp = from;
    m.to_stamp = to;
    m.motion = sim::pose_from_isometry(motion);  // in the camera frame
    copy_covariance_translation_first(covariance, m.covariance);
  }

  // DL_Reset of the odometries: this frame starts a new map at the pose the last motion predicts
  // for it (the odometry's own constant-velocity guess), so vo.tum goes on without a jump; the
  // motion into this frame is not measured, and fusion bridges that one interval.
  void restart(TimeNs stamp) {
    odometry_.reset_to(last_T_w_c_ * last_motion_);
    send_estimator_health(p_, stamp, EstimatorId::kVisualOdometry, last_state_,
                          "restarting: a new map from this frame at its predicted pose (CAN reset)");
    reported_ = false;  // the next frame's health is reported whatever it is
  }

  void publish_health(TimeNs stamp, const est::vo::VoFrameResult& r) {
    const EstimatorState state = state_of(r.health);
    if (reported_ && state == last_state_ && r.reason == last_reason_) return;
    reported_ = true;
    last_state_ = state;
    last_reason_ = r.reason;
    char text[150];  // shorter than the reason field, which always ends in a terminator
    const std::string reason(est::vo::to_string(r.reason));
    std::snprintf(text, sizeof text, "%s (%d features, %d stereo points, %d inliers)", reason.c_str(),
                  r.features, r.stereo_points, r.inliers);
    send_estimator_health(p_, stamp, EstimatorId::kVisualOdometry, state, text);
  }

  Pipeline& p_;
  est::vo::VisualOdometry odometry_;
  std::unique_ptr<LocalBaTask> ba_task_;  // null in inline mode
  bool ba_wanted_ = false;
  Eigen::Isometry3d T_body_camera_;
  Eigen::Isometry3d T_deck_world_;  // the odometry's world is the first frame's camera
  ResetWatch resets_;
  PauseWatch pause_;
  Eigen::Isometry3d last_T_w_c_ = Eigen::Isometry3d::Identity();   // the latest frame's pose
  Eigen::Isometry3d last_motion_ = Eigen::Isometry3d::Identity();  // into it, if it was tracked
  std::array<OdometryMessage, 1> staged_{};
  std::size_t staged_count_ = 0;
  bool reported_ = false;
  EstimatorState last_state_ = EstimatorState::kOk;
  est::vo::TrackingReason last_reason_ = est::vo::TrackingReason::kNone;
};

}  // namespace

void run_visual_odometry_task(Pipeline& p) {
  // Allocated once, before the first frame: the odometry's pools and its bounded local map. A rig
  // without a right camera has no stereo odometry.
  std::unique_ptr<VisualOdometryRunner> runner;
  if (p.config.visual_odometry.enabled && p.rig.camera && p.rig.camera->has_right) {
    runner = std::make_unique<VisualOdometryRunner>(p, *p.rig.camera);
  }
  run_queue_task(
      p, TaskId::kVisualOdometry,
      [&p, &runner]() -> std::optional<TimeNs> {
        CameraMessage msg;
        if (!p.camera_queue.pop(msg)) return std::nullopt;
        if (runner) runner->process(*msg.frame);
        return msg.frame->stamp;  // the slot returns to the pool when msg goes out of scope
      },
      [&runner] {
        if (runner) runner->publish_staged();
      });
}

}  // namespace deckloc::app
