#include "firmware_app/service/local_ba_task.hpp"

#include <stdexcept>
#include <utility>

namespace deckloc::app {
namespace {

ThreadConfig thread_of(const BundleAdjustmentTaskConfig& cfg, bool lock_step) {
  ThreadConfig t;
  t.name = "local_bundle_adjustment";
  t.cpu = cfg.cpu;
  t.priority = lock_step ? 0 : cfg.priority;
  t.trigger = TaskTrigger::kQueue;
  return t;
}

}  // namespace

LocalBaTask::LocalBaTask(const BundleAdjustmentTaskConfig& cfg, bool lock_step, const est::vo::LocalBaConfig& ba,
                         TaskStats& stats)
    : config_(ba), stats_(stats) {
  thread_ = start_task_thread(thread_of(cfg, lock_step), [this] { run(); }, &placement_);
}

LocalBaTask::~LocalBaTask() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool LocalBaTask::idle() {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_ == State::kIdle;
}

void LocalBaTask::submit(est::vo::LocalBaProblem problem) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_ != State::kIdle) throw std::logic_error("LocalBaTask::submit while a problem is in flight");
    problem_ = std::move(problem);
    state_ = State::kSubmitted;
  }
  cv_.notify_all();
}

std::optional<est::vo::LocalBaResult> LocalBaTask::take_locked() {
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  if (state_ != State::kDone) return std::nullopt;
  state_ = State::kIdle;
  return std::move(result_);
}

std::optional<est::vo::LocalBaResult> LocalBaTask::take_ready() {
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return std::nullopt;
  return take_locked();
}

std::optional<est::vo::LocalBaResult> LocalBaTask::take_blocking() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return state_ != State::kSubmitted || error_; });
  return take_locked();
}

void LocalBaTask::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || state_ == State::kSubmitted; });
    if (stop_) return;  // the run is over: a problem not yet started is not worth solving
    const est::vo::LocalBaProblem problem = std::move(problem_);
    lock.unlock();
    // The solve runs without the lock: the tracking thread only ever finds the slots busy for
    // the moves above and below.
    const TimeNs wall0 = wall_time_ns(), cpu0 = thread_cpu_time_ns();
    est::vo::LocalBaResult result;
    std::exception_ptr error;
    try {
      result = est::vo::solve_local_ba(problem, config_);
    } catch (...) {
      error = std::current_exception();
    }
    stats_.record(wall_time_ns() - wall0, thread_cpu_time_ns() - cpu0);
    lock.lock();
    result_ = std::move(result);
    error_ = error;
    state_ = State::kDone;
    cv_.notify_all();
  }
}

}  // namespace deckloc::app
