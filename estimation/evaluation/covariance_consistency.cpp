#include "estimation/evaluation/covariance_consistency.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace deckloc::est {
namespace {

double yaw_of(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

double wrapped(double angle) { return std::remainder(angle, 2.0 * M_PI); }

// The uncertainty reported at time t, if any lies within the tolerance.
const ReportedPoseUncertainty* at_time(const std::vector<ReportedPoseUncertainty>& u, double t,
                                       double tolerance) {
  auto it = std::lower_bound(u.begin(), u.end(), t - tolerance,
                             [](const ReportedPoseUncertainty& r, double v) { return r.t < v; });
  if (it == u.end() || it->t > t + tolerance) return nullptr;
  return &*it;
}

}  // namespace

CovarianceConsistency covariance_consistency(
    const std::vector<AssociatedPose>& pairs,
    const std::vector<ReportedPoseUncertainty>& uncertainty, double max_time_diff_s) {
  if (!(max_time_diff_s >= 0.0))
    throw std::invalid_argument("covariance_consistency: max_time_diff_s must be >= 0");
  for (std::size_t i = 1; i < uncertainty.size(); ++i) {
    if (uncertainty[i].t < uncertainty[i - 1].t) {
      throw std::invalid_argument(
          "covariance_consistency: the reported uncertainties are not in time order");
    }
  }
  CovarianceConsistency c;
  double horizontal_nees = 0, yaw_nees = 0, squared_error = 0, variance = 0;
  std::size_t within = 0;
  for (const AssociatedPose& p : pairs) {
    const ReportedPoseUncertainty* u = at_time(uncertainty, p.t, max_time_diff_s);
    if (u == nullptr) {
      ++c.without_uncertainty;
      continue;
    }
    const Eigen::LLT<Eigen::Matrix2d> llt(u->horizontal_covariance);
    if (llt.info() != Eigen::Success || !u->horizontal_covariance.allFinite() ||
        !(u->yaw_variance > 0.0) || !std::isfinite(u->yaw_variance)) {
      ++c.invalid_uncertainty;
      continue;
    }
    const Eigen::Vector2d e = (p.est_pose.translation() - p.gt_pose.translation()).head<2>();
    const double nees = e.dot(llt.solve(e));
    const double yaw_error = wrapped(yaw_of(p.est_pose) - yaw_of(p.gt_pose));
    horizontal_nees += nees;
    if (nees <= kChiSquare2Dof95) ++within;
    yaw_nees += yaw_error * yaw_error / u->yaw_variance;
    squared_error += e.squaredNorm();
    variance += u->horizontal_covariance.trace();
    const Eigen::Matrix2d& P = u->horizontal_covariance;
    const double half_trace = 0.5 * P.trace();
    const double largest =
        half_trace + std::sqrt(std::max(0.0, half_trace * half_trace - P.determinant()));
    c.series.push_back({p.t, e.norm(), std::sqrt(kChiSquare2Dof95 * largest)});
    ++c.samples;
  }
  if (c.samples == 0) return c;
  const double n = static_cast<double>(c.samples);
  c.mean_horizontal_nees = horizontal_nees / n;
  c.fraction_within_95 = static_cast<double>(within) / n;
  c.mean_yaw_nees = yaw_nees / n;
  c.rms_horizontal_error_m = std::sqrt(squared_error / n);
  c.rms_horizontal_sigma_m = std::sqrt(variance / n);
  return c;
}

}  // namespace deckloc::est
