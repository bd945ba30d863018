#pragma once
// The gyro's rotation of the body over a node interval: the latest angular-rate samples (body
// frame), each held from its stamp to the next sample's (zero-order hold, as the IMU's own
// integration period), composed as R = Π exp(ω_k Δt_k). A third, independent witness of each
// interval's rotation: when the camera and the lidar disagree it tells which one turned
// (FusionEstimator::decide). It measures the body's rotation against inertial space, the
// odometries against the deck, so the ship's own roll and pitch rates are in its error
// (GyroArbiterConfig). Fixed capacity, set at construction: the oldest samples are overwritten.
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

namespace deckloc::est::fusion {

struct GyroSample {
  double t_s = 0;
  Eigen::Vector3d rate_body_radps = Eigen::Vector3d::Zero();
};

class GyroRotationBuffer {
 public:
  // `capacity`: samples held; `max_gap_s`: longer between two samples (or between an end of the
  // asked interval and the nearest sample) and the rotation across is unknown.
  GyroRotationBuffer(std::size_t capacity, double max_gap_s);

  // Appends the next sample; one not later than the latest is ignored (counted).
  void add(const GyroSample& sample);
  // R_{body(t0) body(t1)}, when samples cover [t0, t1] without a gap; nullopt otherwise.
  std::optional<Eigen::Matrix3d> rotation_between(double t0, double t1) const;
  void clear() { count_ = 0; }
  std::size_t size() const { return count_; }
  std::size_t out_of_order() const { return out_of_order_; }

 private:
  const GyroSample& at(std::size_t i) const { return ring_[(head_ + i) % ring_.size()]; }

  std::vector<GyroSample> ring_;
  std::size_t head_ = 0, count_ = 0;
  std::size_t out_of_order_ = 0;
  double max_gap_s_;
};

}  // namespace deckloc::est::fusion
