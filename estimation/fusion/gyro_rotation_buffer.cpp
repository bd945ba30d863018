#include "estimation/fusion/gyro_rotation_buffer.hpp"

#include <algorithm>

namespace deckloc::est::fusion {
namespace {

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle <= 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

}  // namespace

GyroRotationBuffer::GyroRotationBuffer(std::size_t capacity, double max_gap_s)
    : ring_(std::max<std::size_t>(capacity, 2)), max_gap_s_(max_gap_s) {}

void GyroRotationBuffer::add(const GyroSample& sample) {
  if (count_ > 0 && sample.t_s <= at(count_ - 1).t_s) {
    ++out_of_order_;
    return;
  }
  if (count_ == ring_.size()) {
    head_ = (head_ + 1) % ring_.size();
    --count_;
  }
  ring_[(head_ + count_) % ring_.size()] = sample;
  ++count_;
}

std::optional<Eigen::Matrix3d> GyroRotationBuffer::rotation_between(double t0, double t1) const {
  if (count_ == 0 || t1 <= t0) return std::nullopt;
  // The sample in force at t0: the latest at or before it (or the first, if it follows t0 closely).
  std::size_t i = 0;
  while (i + 1 < count_ && at(i + 1).t_s <= t0) ++i;
  if (at(i).t_s > t0 + max_gap_s_ || at(i).t_s < t0 - max_gap_s_) return std::nullopt;
  const double last = at(count_ - 1).t_s;
  if (last < t1 - max_gap_s_) return std::nullopt;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  double t = t0;
  for (; i < count_ && t < t1; ++i) {
    const double next = i + 1 < count_ ? std::min(at(i + 1).t_s, t1) : t1;
    if (next - at(i).t_s > max_gap_s_ && i + 1 < count_) return std::nullopt;
    if (next > t) R = R * exp_so3(at(i).rate_body_radps * (next - t));
    t = std::max(t, next);
  }
  return R;
}

}  // namespace deckloc::est::fusion
