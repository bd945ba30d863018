#pragma once
// The local bundle adjustment (paper eq. 12) as its own low-priority task beside the visual
// odometry (issue 5: "off the tracking thread so tracking never waits for it"). The visual
// odometry task owns it and feeds it one problem at a time - a bounded copy of the keyframe
// window taken by est::vo::VisualOdometry::local_ba_problem() - and takes the result back to
// VisualOdometry::apply_local_ba() on its own thread, which checks the map version.
//
// Hand-off: a single slot each way, nothing queued. submit() only when idle(); the result waits
// in its slot until taken. take_ready() never blocks (if the BA thread holds the slot's lock for
// its few-microsecond exchange, it reports nothing this time); take_blocking() waits for the
// solve, which lock-step uses at the next keyframe so that where a result lands does not depend
// on thread timing. An exception in the solver is rethrown by the next take.
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "estimation/visual_odometry/local_bundle_adjustment.hpp"
#include "firmware_app/config/config_types.hpp"
#include "firmware_app/runtime/realtime_thread.hpp"
#include "firmware_app/runtime/task_stats.hpp"

namespace deckloc::app {

class LocalBaTask {
 public:
  // Starts the thread at `cfg`'s cpu and priority (priority 0 when `lock_step`, as for every task:
  // see service.cpp); each solve's run time goes to `stats`.
  LocalBaTask(const BundleAdjustmentTaskConfig& cfg, bool lock_step, const est::vo::LocalBaConfig& ba,
              TaskStats& stats);
  ~LocalBaTask();  // stops and joins; a problem being solved is finished first
  LocalBaTask(const LocalBaTask&) = delete;
  LocalBaTask& operator=(const LocalBaTask&) = delete;

  // Nothing submitted and not yet taken.
  bool idle();
  // Precondition idle(); throws std::logic_error otherwise.
  void submit(est::vo::LocalBaProblem problem);
  std::optional<est::vo::LocalBaResult> take_ready();
  // Waits for the submitted problem's result; nullopt when idle.
  std::optional<est::vo::LocalBaResult> take_blocking();

  const ThreadPlacement& placement() const { return placement_; }

 private:
  enum class State { kIdle, kSubmitted, kDone };
  void run();
  std::optional<est::vo::LocalBaResult> take_locked();

  const est::vo::LocalBaConfig config_;
  TaskStats& stats_;
  std::mutex mutex_;
  std::condition_variable cv_;
  State state_ = State::kIdle;
  bool stop_ = false;
  est::vo::LocalBaProblem problem_;
  est::vo::LocalBaResult result_;
  std::exception_ptr error_;
  ThreadPlacement placement_;
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace deckloc::app
