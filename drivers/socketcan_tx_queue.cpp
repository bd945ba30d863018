#include "drivers/socketcan_tx_queue.hpp"

namespace deckloc::drivers {

CanTxQueue::CanTxQueue(std::size_t capacity) : slots_(capacity == 0 ? 1 : capacity) {}

std::size_t CanTxQueue::best_index() const {
  if (best_valid_) return cached_best_;
  std::size_t best = slots_.size();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].used && (best == slots_.size() || before(slots_[i], slots_[best]))) best = i;
  }
  cached_best_ = best;
  best_valid_ = true;
  return best;
}

std::size_t CanTxQueue::worst_index() const {
  std::size_t worst = slots_.size();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].used && (worst == slots_.size() || before(slots_[worst], slots_[i]))) worst = i;
  }
  return worst;
}

bool CanTxQueue::push(const hal::CanFrame& frame, TimeNs deadline) {
  Slot incoming{frame, deadline, next_order_++, true};
  bool dropped = false;
  if (used_ == slots_.size()) {
    const std::size_t worst = worst_index();
    if (!before(incoming, slots_[worst])) return false;  // the new frame is the least important
    slots_[worst].used = false;
    --used_;
    dropped = true;
  }
  for (Slot& s : slots_) {
    if (!s.used) {
      s = incoming;
      ++used_;
      break;
    }
  }
  best_valid_ = false;
  return !dropped;
}

const hal::CanFrame* CanTxQueue::front() const {
  if (used_ == 0) return nullptr;
  return &slots_[best_index()].frame;
}

void CanTxQueue::pop() {
  if (used_ == 0) return;
  slots_[best_index()].used = false;
  --used_;
  best_valid_ = false;
}

std::size_t CanTxQueue::expire(TimeNs now) {
  std::size_t n = 0;
  for (Slot& s : slots_) {
    if (s.used && s.deadline < now) {
      s.used = false;
      --used_;
      ++n;
    }
  }
  if (n > 0) best_valid_ = false;
  return n;
}

}  // namespace deckloc::drivers
