#include "estimation/evaluation/association.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

namespace deckloc::est {
namespace {

// A NaN time would compare false against everything and be "matched" anywhere; reject it too.
void require_time_ordered(const Trajectory& trajectory, const char* name) {
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    if (!std::isfinite(trajectory[i].t)) {
      throw std::invalid_argument(std::string(name) + " trajectory has a non-finite time at pose " +
                                  std::to_string(i));
    }
    if (i > 0 && trajectory[i].t < trajectory[i - 1].t) {
      throw std::invalid_argument(std::string(name) + " trajectory is not in time order at pose " +
                                  std::to_string(i));
    }
  }
}

// Pose at fraction alpha in [0, 1] of the way from `from` to `to`: translation linearly, rotation
// along the shortest great arc (slerp), so the interpolated rotation has constant angular rate.
Eigen::Isometry3d interpolate_pose(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to,
                                   double alpha) {
  const Eigen::Quaterniond q_from(from.rotation());
  const Eigen::Quaterniond q_to(to.rotation());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q_from.slerp(alpha, q_to).normalized().toRotationMatrix();
  pose.translation() = (1.0 - alpha) * from.translation() + alpha * to.translation();
  return pose;
}

}  // namespace

Association associate_by_time(const Trajectory& gt, const Trajectory& est,
                              const AssociationConfig& config) {
  if (!(config.max_gap_s >= 0.0) || !(config.max_time_diff_s >= 0.0)) {
    throw std::invalid_argument("association tolerances must be non-negative");
  }
  require_time_ordered(gt, "ground-truth");
  require_time_ordered(est, "estimate");

  Association result;
  result.pairs.reserve(est.size());
  for (const TimedPose& estimate : est) {
    const double t = estimate.t;
    if (gt.empty() || t < gt.front().t || t > gt.back().t) {
      ++result.counts.unmatched_outside_gt_span;
      continue;
    }
    // First gt pose strictly later than t; t lies in [before.t, after.t) or on the last gt pose.
    const auto after = std::upper_bound(gt.begin(), gt.end(), t,
                                        [](double time, const TimedPose& p) { return time < p.t; });
    const TimedPose& before = *std::prev(after);
    if (before.t == t || after == gt.end()) {  // exact hit (after == end implies t == back().t)
      result.pairs.push_back({t, before.T, estimate.T});
      ++result.counts.matched_nearest;
      continue;
    }
    const double dt_before = t - before.t;
    const double dt_after = after->t - t;
    if (dt_before <= config.max_gap_s && dt_after <= config.max_gap_s) {
      const double alpha = dt_before / (after->t - before.t);  // after->t > before.t strictly
      result.pairs.push_back({t, interpolate_pose(before.T, after->T, alpha), estimate.T});
      ++result.counts.matched_interpolated;
      continue;
    }
    const TimedPose& nearest = dt_before <= dt_after ? before : *after;
    if (std::abs(nearest.t - t) <= config.max_time_diff_s) {
      result.pairs.push_back({t, nearest.T, estimate.T});
      ++result.counts.matched_nearest;
    } else {
      ++result.counts.unmatched_no_gt_within_tolerance;
    }
  }
  return result;
}

}  // namespace deckloc::est
