#pragma once
// Counts messages that are somewhere in the pipeline (queued or being processed). In lock-step
// mode the acquisition task releases the next sample only when the count is back to zero, so
// every sample is fully processed, in the same order, on every run: that is what makes a run
// deterministic although the tasks are separate threads. At the end of any run it tells when
// the pipeline has drained.
#include <condition_variable>
#include <cstdint>
#include <mutex>

#include "hal/time.hpp"

namespace deckloc::app {

class InFlightTracker {
 public:
  void add(std::int64_t n = 1) {
    std::lock_guard<std::mutex> lock(mutex_);
    count_ += n;
  }
  void done(std::int64_t n = 1) {
    std::lock_guard<std::mutex> lock(mutex_);
    count_ -= n;
    if (count_ <= 0) idle_.notify_all();
  }
  void wait_idle() {
    std::unique_lock<std::mutex> lock(mutex_);
    idle_.wait(lock, [this] { return count_ <= 0 || aborted_; });
  }
  // A task has failed and will not report back: release every waiter now and from now on, so the
  // service can stop and report instead of hanging.
  void abort() {
    std::lock_guard<std::mutex> lock(mutex_);
    aborted_ = true;
    idle_.notify_all();
  }
  bool aborted() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return aborted_;
  }
  // Returns false if still busy after `timeout_ns` of wall time.
  bool wait_idle_for(TimeNs timeout_ns) {
    std::unique_lock<std::mutex> lock(mutex_);
    return idle_.wait_for(lock, std::chrono::nanoseconds(timeout_ns),
                          [this] { return count_ <= 0 || aborted_; }) &&
           !aborted_;
  }
  std::int64_t count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable idle_;
  std::int64_t count_ = 0;
  bool aborted_ = false;
};

}  // namespace deckloc::app
