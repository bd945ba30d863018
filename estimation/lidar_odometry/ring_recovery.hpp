#pragma once
// Recovers the beam (ring) of every point of a sweep that has no ring field (KITTI .bin), from
// its elevation angle, for any beam count and any beam spacing: the elevations of one beam form a
// narrow peak in the elevation histogram, and beams are separated by empty gaps.
#include <cstdint>
#include <vector>

#include "estimation/lidar_odometry/lidar_odometry_config.hpp"
#include "estimation/lidar_odometry/lidar_point.hpp"

namespace deckloc::est::lo {

class RingRecovery {
 public:
  explicit RingRecovery(const RingRecoveryConfig& config);

  // Assigns point.ring to every point (0 = lowest beam seen). Returns the number of rings found.
  // When `beams` is configured and the histogram shows a different count (beams merged at short
  // range, or split by noise), rings are spaced uniformly between the lowest and highest
  // elevation seen instead.
  int assign(std::vector<LidarPoint>& points);

 private:
  RingRecoveryConfig config_;
  std::vector<std::uint32_t> histogram_;  // allocated once: 180 degrees at the bin width
  std::vector<std::int32_t> ring_of_bin_;
};

}  // namespace deckloc::est::lo
