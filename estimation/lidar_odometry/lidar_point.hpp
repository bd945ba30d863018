#pragma once
// The lidar odometry's own input: one sweep of a spinning lidar as plain points. estimation/ sees
// no HAL, so the service converts hal::LidarScan into this; a test builds one directly.
#include <cstdint>
#include <vector>

namespace deckloc::est::lo {

// The ring of a point whose beam is not known (KITTI .bin scans): recovered from elevation.
inline constexpr std::uint16_t kUnknownRing = 0xFFFF;

struct LidarPoint {
  float x = 0.f, y = 0.f, z = 0.f;  // lidar frame at the point's own capture time, metres
  float intensity = 0.f;            // 0..1
  float time_offset_s = 0.f;        // capture time relative to the sweep start
  std::uint16_t ring = kUnknownRing;
};

struct LidarSweep {
  double stamp_s = 0.0;           // start of the sweep
  double duration_s = 0.1;        // time the head takes for one turn
  std::vector<LidarPoint> points;  // in firing order
};

}  // namespace deckloc::est::lo
