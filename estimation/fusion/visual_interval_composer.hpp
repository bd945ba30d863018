#pragma once
// Chains the visual odometry's frame-to-frame motions (30 Hz, already in the body frame) into the
// motion over one node interval (the lidar's 10 Hz stamps, which fall between camera frames).
// Whole frames inside the interval are composed; the frames that straddle either end contribute
// the fraction of their motion that lies inside (constant velocity over one frame), with that
// fraction of their covariance (noise that accumulates like a random walk over the frame).
// Covariances propagate through each composition (se3_tangent.hpp). Fixed capacity, set at
// construction: the oldest increments are discarded once nodes have moved past them.
#include <cstddef>
#include <optional>
#include <vector>

#include "estimation/fusion/se3_tangent.hpp"

namespace deckloc::est::fusion {

struct TimedMotion {
  double from_s = 0, to_s = 0;
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();  // T_from_to, body frame
  Matrix6d covariance = Matrix6d::Zero();
};

class VisualIntervalComposer {
 public:
  // `capacity`: increments held (a few node intervals' worth of frames); `gap_tolerance_s`: two
  // increments are contiguous when one's end and the next's start differ by less than this.
  VisualIntervalComposer(std::size_t capacity, double gap_tolerance_s);

  // Appends the next increment. One that does not start where the previous ended (a tracking
  // loss in between) leaves a gap: no interval across it can be composed.
  void add(const TimedMotion& increment);
  // The motion from t0 to t1, when contiguous increments cover [t0, t1]; nullopt otherwise.
  std::optional<TimedMotion> between(double t0, double t1) const;
  // The end of the latest increment, or nullopt when empty.
  std::optional<double> covered_until() const;
  // The motion from t0 to the end of the latest increment (forward prediction), when contiguous.
  std::optional<TimedMotion> since(double t0) const;
  // Forgets increments that end at or before t.
  void discard_until(double t);
  std::size_t size() const { return count_; }

 private:
  const TimedMotion& at(std::size_t i) const { return ring_[(head_ + i) % ring_.size()]; }

  std::vector<TimedMotion> ring_;
  std::size_t head_ = 0, count_ = 0;
  double gap_tolerance_s_;
};

}  // namespace deckloc::est::fusion
