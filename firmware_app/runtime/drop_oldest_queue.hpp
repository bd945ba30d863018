#pragma once
// The queue between two tasks (DESIGN.md, Real-time rules): fixed capacity from the config; when
// full, the producer drops the oldest entry and counts it. The producer never blocks and the queue
// never grows. Entries that own pool slots give them back when dropped, by destruction.
#include <atomic>
#include <cstdint>
#include <string>
#include <utility>

#include "firmware_app/runtime/bounded_mpmc_queue.hpp"

namespace deckloc::app {

struct QueueCounters {
  std::uint64_t pushed = 0;
  std::uint64_t popped = 0;
  std::uint64_t dropped = 0;  // oldest entries discarded because the queue was full
  std::size_t capacity = 0;
  std::size_t high_water = 0;
};

template <typename T>
class DropOldestQueue {
 public:
  DropOldestQueue(std::string name, std::size_t capacity)
      : name_(std::move(name)), queue_(capacity) {}

  const std::string& name() const { return name_; }

  // Returns how many older entries were dropped to make room. Usually 0 or 1, but it can be more:
  // while the consumer is in the middle of popping, its cell is not yet free, so the producer may
  // have to drop a second entry.
  std::size_t push(T value) {
    std::size_t dropped_now = 0;
    while (!queue_.try_push(value)) {
      T oldest{};
      if (queue_.try_pop(oldest)) ++dropped_now;
    }
    dropped_.fetch_add(dropped_now, std::memory_order_relaxed);
    pushed_.fetch_add(1, std::memory_order_relaxed);
    update_high_water();
    return dropped_now;
  }

  // Pushes only if there is room (moves from `value` then); never drops. For lock-step mode,
  // where the producer may wait for the consumer instead of dropping.
  bool try_push(T& value) {
    if (!queue_.try_push(value)) return false;
    pushed_.fetch_add(1, std::memory_order_relaxed);
    update_high_water();
    return true;
  }

  bool pop(T& out) {
    if (!queue_.try_pop(out)) return false;
    popped_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }

  std::size_t size_approx() const { return queue_.size_approx(); }

  QueueCounters counters() const {
    QueueCounters c;
    c.pushed = pushed_.load(std::memory_order_relaxed);
    c.popped = popped_.load(std::memory_order_relaxed);
    c.dropped = dropped_.load(std::memory_order_relaxed);
    c.capacity = queue_.capacity();
    c.high_water = high_water_.load(std::memory_order_relaxed);
    return c;
  }

 private:
  void update_high_water() {
    const std::size_t now = queue_.size_approx();
    std::size_t seen = high_water_.load(std::memory_order_relaxed);
    while (now > seen && !high_water_.compare_exchange_weak(seen, now, std::memory_order_relaxed)) {
    }
  }

  std::string name_;
  BoundedMpmcQueue<T> queue_;
  std::atomic<std::uint64_t> pushed_{0}, popped_{0}, dropped_{0};
  std::atomic<std::size_t> high_water_{0};
};

}  // namespace deckloc::app
