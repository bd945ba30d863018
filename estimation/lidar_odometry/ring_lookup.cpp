#include "estimation/lidar_odometry/ring_lookup.hpp"

#include <algorithm>
#include <cmath>

namespace deckloc::est::lo {
namespace {
// Candidates examined on each side of the azimuth of q: the nearest point of a ring to q lies at
// nearly the same azimuth, give or take the sweep's distortion.
constexpr long kAzimuthWindow = 4;
}  // namespace

RingLookup::RingLookup(int max_rings, std::size_t capacity) : by_ring_(static_cast<std::size_t>(max_rings)) {
  const std::size_t per_ring = capacity / static_cast<std::size_t>(std::max(1, max_rings)) + 1;
  for (auto& r : by_ring_) r.reserve(per_ring);
}

void RingLookup::build(const std::vector<Feature>& features) {
  features_ = &features;
  for (auto& r : by_ring_) r.clear();
  for (std::uint32_t i = 0; i < features.size(); ++i) {
    const Feature& f = features[i];
    if (f.ring < by_ring_.size()) by_ring_[f.ring].push_back({azimuth_of(f.p), i});
  }
  for (auto& r : by_ring_) {
    std::sort(r.begin(), r.end(), [](const Entry& a, const Entry& b) { return a.azimuth < b.azimuth; });
  }
}

double RingLookup::azimuth_of(const Eigen::Vector3d& q) { return std::atan2(q.y(), q.x()); }

long RingLookup::nearest_on_ring(const Eigen::Vector3d& q, double az, int ring, double max_distance_m,
                                 long exclude) const {
  if (ring < 0 || ring >= rings() || !features_) return -1;
  const std::vector<Entry>& r = by_ring_[static_cast<std::size_t>(ring)];
  if (r.empty()) return -1;
  const auto at = std::lower_bound(r.begin(), r.end(), az, [](const Entry& e, double a) { return e.azimuth < a; });
  const long n = static_cast<long>(r.size()), centre = static_cast<long>(at - r.begin());
  long best = -1;
  double best_d2 = max_distance_m * max_distance_m;
  for (long k = -kAzimuthWindow; k <= kAzimuthWindow; ++k) {
    const long slot = ((centre + k) % n + n) % n;  // the ring wraps around at +-180 degrees
    const std::uint32_t idx = r[static_cast<std::size_t>(slot)].index;
    if (static_cast<long>(idx) == exclude) continue;
    const double d2 = ((*features_)[idx].p - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = idx;
    }
  }
  return best;
}

}  // namespace deckloc::est::lo
