#include "estimation/fusion/visual_interval_composer.hpp"

#include <algorithm>
#include <cmath>

namespace deckloc::est::fusion {

VisualIntervalComposer::VisualIntervalComposer(std::size_t capacity, double gap_tolerance_s)
    : ring_(std::max<std::size_t>(capacity, 1)), gap_tolerance_s_(gap_tolerance_s) {}

void VisualIntervalComposer::add(const TimedMotion& increment) {
  if (increment.to_s <= increment.from_s) return;
  if (count_ == ring_.size()) {  // full: the oldest increment goes
    head_ = (head_ + 1) % ring_.size();
    --count_;
  }
  ring_[(head_ + count_) % ring_.size()] = increment;
  ++count_;
}

std::optional<TimedMotion> VisualIntervalComposer::between(double t0, double t1) const {
  if (count_ == 0 || t1 <= t0) return std::nullopt;
  std::size_t first = count_;
  for (std::size_t i = 0; i < count_; ++i) {
    if (at(i).to_s > t0) {
      first = i;
      break;
    }
  }
  if (first == count_ || at(first).from_s > t0 + gap_tolerance_s_ * 0.5) return std::nullopt;
  TimedMotion out;
  out.from_s = t0;
  out.to_s = t1;
  for (std::size_t i = first; i < count_; ++i) {
    const TimedMotion& m = at(i);
    // A gap inside [t0, t1] (a tracking loss): the motion across it is unknown.
    if (i > first && std::abs(at(i - 1).to_s - m.from_s) >= gap_tolerance_s_) return std::nullopt;
    const double span = m.to_s - m.from_s;
    const double lo = std::max(m.from_s, t0), hi = std::min(m.to_s, t1);
    const double s0 = (lo - m.from_s) / span, s1 = (hi - m.from_s) / span;
    // The piece [s0, s1] of the frame's motion: Exp(-s0·ξ)·Exp(s1·ξ) under constant velocity.
    const Eigen::Isometry3d piece = fraction_of(m.motion, s0).inverse() * fraction_of(m.motion, s1);
    const Matrix6d piece_cov = (s1 - s0) * m.covariance;
    out.covariance = compose_covariance(out.covariance, piece, piece_cov);
    out.motion = out.motion * piece;
    if (m.to_s >= t1) return out;
  }
  return std::nullopt;  // the increments end before t1
}

std::optional<double> VisualIntervalComposer::covered_until() const {
  if (count_ == 0) return std::nullopt;
  return at(count_ - 1).to_s;
}

std::optional<TimedMotion> VisualIntervalComposer::since(double t0) const {
  const std::optional<double> end = covered_until();
  if (!end || *end <= t0) return std::nullopt;
  return between(t0, *end);
}

void VisualIntervalComposer::discard_until(double t) {
  while (count_ > 0 && at(0).to_s <= t) {
    head_ = (head_ + 1) % ring_.size();
    --count_;
  }
}

}  // namespace deckloc::est::fusion
