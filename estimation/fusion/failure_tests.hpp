#pragma once
// The tests that decide whether a sensor's motion over one node interval may enter the graph:
// the paper's motion-model probability (eq. 17), a chi-square gate on the disagreement of the two
// sensors, and the admission state of each sensor with re-admission hysteresis.
#include <Eigen/Geometry>

#include "estimation/fusion/fusion_config.hpp"
#include "estimation/fusion/fusion_types.hpp"

namespace deckloc::est::fusion {

// Eq. 17 on body-frame x, y and yaw: `measured` is a sensor's motion over the interval, `predicted`
// the constant-velocity motion model's (the fused previous interval). In (0, 1].
double motion_model_probability(const Eigen::Isometry3d& measured, const Eigen::Isometry3d& predicted,
                                const MotionModelTestConfig& config);

// The chi-square quantile for `dof` degrees of freedom at the probability of `z` standard normal
// deviations (Wilson–Hilferty: within 2 % for dof >= 3 at 99.9 %, a little above the exact value).
double chi_square_quantile(int dof, double z);

struct Disagreement {
  double chi2 = 0;
  int dof = 6;
};

// Mahalanobis distance² of Log(A⁻¹·B) given the sum of both covariances (both right perturbations
// in the same frame). Directions with a variance above `unobserved_variance` (a degenerate axis)
// are not counted.
Disagreement disagreement_of(const Eigen::Isometry3d& A, const Matrix6d& cov_a, const Eigen::Isometry3d& B,
                             const Matrix6d& cov_b, double unobserved_variance);

// Which of two disagreeing motions is the likelier one in error: the one whose own covariance
// explains their difference Log(A⁻¹·B) best (the smaller Mahalanobis distance under it: the
// noisier along it). True for A.
bool first_likelier_in_error(const Eigen::Isometry3d& A, const Matrix6d& cov_a, const Eigen::Isometry3d& B,
                             const Matrix6d& cov_b);

// A sensor's admission: out at once when a test fails; in again only after `readmit_intervals`
// consecutive intervals in which every test passed.
class SensorGate {
 public:
  explicit SensorGate(int readmit_intervals) : readmit_intervals_(readmit_intervals) {}
  // One interval's outcome; returns whether the sensor's factors enter the graph.
  bool update(bool passed);
  // Admits the sensor now (no other sensor is in use, so there is nothing to wait for).
  bool admit() {
    admitted_ = true;
    passes_ = 0;
    return true;
  }
  bool admitted() const { return admitted_; }
  bool recovering() const { return !admitted_ && passes_ > 0; }

 private:
  int readmit_intervals_;
  bool admitted_ = true;
  int passes_ = 0;
};

}  // namespace deckloc::est::fusion
