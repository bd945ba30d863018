#include "estimation/fusion/window_disagreement_test.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "estimation/fusion/failure_tests.hpp"
#include "estimation/fusion/odometry_error_model.hpp"

namespace deckloc::est::fusion {

WindowDisagreementTest::WindowDisagreementTest(int intervals, double gate_z, double unobserved_variance,
                                               const OdometryErrorConfig& visual, const OdometryErrorConfig& lidar)
    : intervals_(static_cast<std::size_t>(std::clamp(intervals, 0, static_cast<int>(kCapacity)))),
      gate_z_(gate_z),
      unobserved_variance_(unobserved_variance),
      error_{visual, lidar} {}

void WindowDisagreementTest::add(double dt_s, const Eigen::Isometry3d& visual, const Matrix6d& visual_covariance,
                                 const Eigen::Isometry3d& lidar, const Matrix6d& lidar_covariance) {
  if (intervals_ == 0) return;
  Interval& i = ring_[next_];
  i.dt_s = dt_s;
  i.motion[0] = visual;
  i.motion[1] = lidar;
  i.covariance[0] = visual_covariance;
  i.covariance[1] = lidar_covariance;
  next_ = (next_ + 1) % kCapacity;
  count_ = std::min(count_ + 1, kCapacity);
}

WindowDisagreement WindowDisagreementTest::test() const {
  WindowDisagreement r;
  if (intervals_ == 0 || count_ < intervals_) return r;
  // Oldest first: each sensor's motions composed over the window, with their covariances.
  Eigen::Isometry3d composed[2] = {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  Matrix6d covariance[2] = {Matrix6d::Zero(), Matrix6d::Zero()};
  double span_s = 0;
  for (std::size_t k = intervals_; k > 0; --k) {
    const Interval& i = ring_[(next_ + kCapacity - k) % kCapacity];
    span_s += i.dt_s;
    for (int s = 0; s < 2; ++s) {
      covariance[s] = compose_covariance(covariance[s], i.motion[s], i.covariance[s]);
      composed[s] = composed[s] * i.motion[s];
    }
  }
  // White pose noise at both ends of the window, and the random walk over its span. The reported
  // covariances are summed as if independent, without the walk's scale for their persistence
  // (OdometryErrorConfig::reported_walk_scale): such a persistent error is what this gate is for.
  // With the scale it left the lidar's 0.38 m along the deck within one second (nominal, 94-95 s)
  // in, and the fused maximum there rose from 0.065 to 0.080 m.
  for (int s = 0; s < 2; ++s) {
    covariance[s] += 2.0 * white_pose_covariance(error_[s]) + drift_covariance(error_[s], span_s);
  }
  const Disagreement d = disagreement_of(composed[0], covariance[0], composed[1], covariance[1], unobserved_variance_);
  r.tested = true;
  r.chi2 = d.chi2;
  r.dof = d.dof;
  r.threshold = chi_square_quantile(std::max(d.dof, 1), gate_z_);
  r.visual_likelier = first_likelier_in_error(composed[0], covariance[0], composed[1], covariance[1]);
  return r;
}

}  // namespace deckloc::est::fusion
