#pragma once
// A restart of a task requested from another thread (DL_Reset over CAN, decoded by the output
// task): the requester counts, and the task restarts once for each count it has not seen yet, at
// its next input; requests arriving before that input are one restart. Lock-free, no allocation.
#include <atomic>
#include <cstdint>

namespace deckloc::app {

class ResetRequests {
 public:
  void request() { count_.fetch_add(1, std::memory_order_release); }
  std::uint32_t count() const { return count_.load(std::memory_order_acquire); }

 private:
  std::atomic<std::uint32_t> count_{0};
};

// One task's view of a ResetRequests: take() is true once per new request.
class ResetWatch {
 public:
  explicit ResetWatch(const ResetRequests& requests) : requests_(requests), seen_(requests.count()) {}
  bool take() {
    const std::uint32_t n = requests_.count();
    if (n == seen_) return false;
    seen_ = n;
    return true;
  }

 private:
  const ResetRequests& requests_;
  std::uint32_t seen_;
};

}  // namespace deckloc::app
