#pragma once
// How honest a reported covariance is: the normalised estimation error squared (NEES, e^T Σ^-1 e)
// of each pose's horizontal position and of its heading against the ground truth at its time,
// unaligned, because the covariance describes the error in the frame as given (for deckloc's fused
// poses, the deck's). For errors drawn from the reported covariance the horizontal NEES averages 2
// (chi-square with 2 degrees of freedom), 95 % of the errors fall inside their 95 % ellipse, and
// the heading's NEES averages 1. Well below says the covariance is pessimistic (the aircraft's
// other computers would distrust a good pose), well above that it is optimistic (they would trust
// a bad one).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "estimation/evaluation/association.hpp"

namespace deckloc::est {

// chi-square quantile, 2 degrees of freedom, 0.95: -2 ln(0.05).
inline constexpr double kChiSquare2Dof95 = 5.991464547107979;

// What an estimator reported with one pose: the covariance of its horizontal position (world x, y)
// and the variance of its heading (yaw of R = Rz(yaw) Ry(pitch) Rx(roll)).
struct ReportedPoseUncertainty {
  double t = 0;
  Eigen::Matrix2d horizontal_covariance = Eigen::Matrix2d::Zero();  // m²
  double yaw_variance = 0;                                          // rad²
};

// One judged pose, for plots: its horizontal error and the radius of its 95 % ellipse's long axis
// (sqrt(chi-square quantile x largest eigenvalue): the error of an honest report stays inside it
// 95 % of the time, whichever way it points).
struct UncertaintySeriesSample {
  double t = 0;
  double horizontal_error_m = 0;
  double radius_95_m = 0;
};

struct CovarianceConsistency {
  std::size_t samples = 0;  // associated poses with a reported uncertainty at their time
  // Associated poses with no reported uncertainty within the tolerance of their time.
  std::size_t without_uncertainty = 0;
  // Reported but unusable: a horizontal covariance that is not positive definite, or a heading
  // variance that is not positive and finite (left out of every figure, counted here).
  std::size_t invalid_uncertainty = 0;
  double mean_horizontal_nees = 0;  // 2 when honest
  // Of the horizontal errors, the share inside their 95 % ellipse; 0.95 when honest.
  double fraction_within_95 = 0;
  double mean_yaw_nees = 0;  // 1 when honest
  double rms_horizontal_error_m = 0;
  double rms_horizontal_sigma_m = 0;            // sqrt of the mean of σx² + σy²
  std::vector<UncertaintySeriesSample> series;  // one per judged pose, in the estimate's order
};

// `uncertainty` in time order (std::invalid_argument otherwise); each pair takes the uncertainty
// whose time is within max_time_diff_s of its own (the files are written with the poses, so the
// stamps agree to the printed digits).
CovarianceConsistency covariance_consistency(
    const std::vector<AssociatedPose>& pairs,
    const std::vector<ReportedPoseUncertainty>& uncertainty, double max_time_diff_s = 1e-6);

}  // namespace deckloc::est
