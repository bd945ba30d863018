#pragma once
// The sliding set of motion pairs hand-eye calibration solves over: a ring of fixed capacity,
// allocated once; a new pair replaces the oldest when full, so the estimate follows the recent
// motions (a mount shift leaves the window after `capacity` pairs) and nothing grows with the run.
#include <cstddef>
#include <vector>

#include "estimation/calibration/motion_pair.hpp"

namespace deckloc::est::calib {

class MotionPairWindow {
 public:
  explicit MotionPairWindow(std::size_t capacity) : ring_(capacity) {}

  void push(const MotionPair& p) {
    if (ring_.empty()) return;
    ring_[next_] = p;
    next_ = (next_ + 1) % ring_.size();
    if (size_ < ring_.size()) ++size_;
  }
  void clear() { size_ = next_ = 0; }
  // Forgets all but the newest `n` pairs (after a mount change: the older ones saw the old mount).
  void keep_latest(std::size_t n) {
    if (n < size_) size_ = n;
  }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return ring_.size(); }

  // The pairs oldest first into `out` (its storage is reused: no allocation once it has grown to
  // the capacity).
  void copy_to(std::vector<MotionPair>& out) const {
    out.clear();
    const std::size_t first = (next_ + ring_.size() - size_) % (ring_.empty() ? 1 : ring_.size());
    for (std::size_t i = 0; i < size_; ++i) out.push_back(ring_[(first + i) % ring_.size()]);
  }

 private:
  std::vector<MotionPair> ring_;
  std::size_t next_ = 0, size_ = 0;
};

}  // namespace deckloc::est::calib
