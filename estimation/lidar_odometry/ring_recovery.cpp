#include "estimation/lidar_odometry/ring_recovery.hpp"

#include <algorithm>
#include <cmath>

namespace deckloc::est::lo {
namespace {

constexpr double kRadToDeg = 57.29577951308232;
constexpr double kHalfCircleDeg = 180.0;

double elevation_deg(const LidarPoint& p) {
  const double horizontal = std::hypot(static_cast<double>(p.x), static_cast<double>(p.y));
  return std::atan2(static_cast<double>(p.z), horizontal) * kRadToDeg;
}

}  // namespace

RingRecovery::RingRecovery(const RingRecoveryConfig& config)
    : config_(config),
      histogram_(static_cast<std::size_t>(std::ceil(kHalfCircleDeg / config.histogram_bin_deg)) + 1),
      ring_of_bin_(histogram_.size(), -1) {}

int RingRecovery::assign(std::vector<LidarPoint>& points) {
  if (points.empty()) return 0;
  const double bin = config_.histogram_bin_deg;
  const auto bin_of = [&](const LidarPoint& p) {
    const double e = elevation_deg(p) + kHalfCircleDeg / 2;  // [0, 180]
    return std::min(histogram_.size() - 1, static_cast<std::size_t>(std::max(0.0, e / bin)));
  };
  std::fill(histogram_.begin(), histogram_.end(), 0u);
  for (const LidarPoint& p : points) ++histogram_[bin_of(p)];

  // Walk the histogram upwards; a run of empty bins wider than the in-beam gap starts a new ring.
  const auto max_empty_bins = static_cast<std::size_t>(std::floor(config_.max_gap_within_beam_deg / bin));
  int rings = 0;
  std::size_t empty_run = 0;
  bool in_ring = false;
  std::size_t first_bin = histogram_.size(), last_bin = 0;
  for (std::size_t b = 0; b < histogram_.size(); ++b) {
    if (histogram_[b] == 0) {
      ++empty_run;
      if (empty_run > max_empty_bins) in_ring = false;
      ring_of_bin_[b] = -1;
      continue;
    }
    if (!in_ring) ++rings;
    in_ring = true;
    empty_run = 0;
    ring_of_bin_[b] = rings - 1;
    first_bin = std::min(first_bin, b);
    last_bin = b;
  }

  if (config_.beams > 0 && rings != config_.beams) {
    // The histogram does not show the configured beams: space them uniformly instead.
    const double lo = static_cast<double>(first_bin), span = std::max(1.0, static_cast<double>(last_bin - first_bin));
    for (LidarPoint& p : points) {
      const double f = (static_cast<double>(bin_of(p)) - lo) / span;
      p.ring = static_cast<std::uint16_t>(std::clamp<long>(std::lround(f * (config_.beams - 1)), 0L,
                                                           static_cast<long>(config_.beams - 1)));
    }
    return config_.beams;
  }
  for (LidarPoint& p : points) p.ring = static_cast<std::uint16_t>(ring_of_bin_[bin_of(p)]);
  return rings;
}

}  // namespace deckloc::est::lo
