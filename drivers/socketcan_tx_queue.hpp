#pragma once
// The SocketCAN backend's transmit queue: frames the kernel could not take at once (ENOBUFS /
// EAGAIN, or the interface down) wait here, highest priority first (the lowest CAN id, as on the
// bus; first come first served within one id), until sent or past their deadline. Fixed capacity,
// allocated at construction; when full, the lowest-priority frame is the one dropped.
#include <cstdint>
#include <vector>

#include "hal/messages.hpp"

namespace deckloc::drivers {

class CanTxQueue {
 public:
  explicit CanTxQueue(std::size_t capacity);

  // Queues `frame` to expire at `deadline`. Returns false if a frame had to be dropped for it
  // (the new one, or a queued one of lower priority); the caller counts the drop.
  bool push(const hal::CanFrame& frame, TimeNs deadline);
  // The highest-priority frame, or nullptr when empty. pop() removes it.
  const hal::CanFrame* front() const;
  void pop();
  // Removes the frames whose deadline is before `now`; returns how many.
  std::size_t expire(TimeNs now);

  std::size_t size() const { return used_; }
  std::size_t capacity() const { return slots_.size(); }
  bool empty() const { return used_ == 0; }

 private:
  struct Slot {
    hal::CanFrame frame;
    TimeNs deadline = 0;
    std::uint64_t order = 0;  // arrival, for FIFO within an id
    bool used = false;
  };
  static bool before(const Slot& a, const Slot& b) {
    return a.frame.id != b.frame.id ? a.frame.id < b.frame.id : a.order < b.order;
  }
  std::size_t best_index() const;
  std::size_t worst_index() const;

  std::vector<Slot> slots_;
  std::size_t used_ = 0;
  std::uint64_t next_order_ = 0;
  mutable std::size_t cached_best_ = 0;
  mutable bool best_valid_ = false;
};

}  // namespace deckloc::drivers
