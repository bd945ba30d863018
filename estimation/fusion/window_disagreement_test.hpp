#pragma once
// The two sensors' motions over the last few node intervals, composed and tested against each
// other: the per-interval chi-square gate (failure_tests.hpp) summed over a window. A bias that
// stays inside the per-interval gate adds up here: the lidar odometry leaving a degenerate stretch
// of the nominal deck 3-5 cm short every sweep, 1-2 sigma of one interval, for 1.3 s.
//
// The fusion fills a window with consecutive intervals in which both odometries passed the
// per-interval tests, whether or not it used them, so that a sensor this test left out stays out
// while the disagreement lasts and comes back once the window has slid past it. An interval
// either failed, or with the lidar degenerate (its error piles up along a direction that changes
// from one interval to the next), empties the window.
#include <array>
#include <cstddef>

#include <Eigen/Geometry>

#include "estimation/fusion/fusion_config.hpp"
#include "estimation/fusion/se3_tangent.hpp"

namespace deckloc::est::fusion {

struct WindowDisagreement {
  bool tested = false;  // the window held window_intervals intervals
  double chi2 = 0;
  double threshold = 0;
  int dof = 0;
  // Which sensor the disagreement is the likelier error of: the one whose own windowed covariance
  // explains it best (the smaller Mahalanobis distance under its own covariance).
  bool visual_likelier = false;
  bool failed() const { return tested && chi2 > threshold; }
};

class WindowDisagreementTest {
 public:
  static constexpr std::size_t kCapacity = 32;  // most intervals a window may span (config checks)

  // `intervals` 0 turns the test off. The error models add each trajectory's white noise at both
  // ends of the window and its random walk over the window's span (sliding_window_graph.hpp).
  WindowDisagreementTest(int intervals, double gate_z, double unobserved_variance, const OdometryErrorConfig& visual,
                         const OdometryErrorConfig& lidar);

  void clear() { count_ = 0; }
  // One node interval of `dt_s` in which both measured: body-frame motions and the covariances
  // their odometries reported.
  void add(double dt_s, const Eigen::Isometry3d& visual, const Matrix6d& visual_covariance,
           const Eigen::Isometry3d& lidar, const Matrix6d& lidar_covariance);
  // The newest window_intervals intervals composed and tested (not tested while fewer are held).
  WindowDisagreement test() const;
  std::size_t size() const { return count_; }

 private:
  struct Interval {
    double dt_s = 0;
    Eigen::Isometry3d motion[2];
    Matrix6d covariance[2];
  };

  std::size_t intervals_;
  double gate_z_;
  double unobserved_variance_;
  OdometryErrorConfig error_[2];
  std::array<Interval, kCapacity> ring_{};
  std::size_t next_ = 0, count_ = 0;
};

}  // namespace deckloc::est::fusion
