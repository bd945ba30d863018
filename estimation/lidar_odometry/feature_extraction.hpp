#pragma once
// Splits a sweep into edge and planar features per ring by the local smoothness of eq. 13,
//   c = | sum_{j in S, j != i} (X_i - X_j) | / (|S| * |X_i|),
// with the usual guards: points next to an occlusion boundary on its far side, and points on
// surfaces nearly parallel to the beam, are never features; each ring is cut into sectors and each
// sector gives at most a fixed number of edges and planar points, so features spread over the scan.
// Flat returns much brighter than their ring's local background are paint points (deck markings).
#include <cstdint>
#include <vector>

#include "estimation/lidar_odometry/feature_set.hpp"
#include "estimation/lidar_odometry/lidar_odometry_config.hpp"
#include "estimation/lidar_odometry/lidar_point.hpp"

namespace deckloc::est::lo {

class FeatureExtractor {
 public:
  FeatureExtractor(const FeatureConfig& config, int max_rings, std::size_t max_points);

  // Every point must carry its ring (see RingRecovery). Features get raw = p = the measured point;
  // deskewing fills p later.
  void extract(const std::vector<LidarPoint>& points, FeatureSet& out);

 private:
  struct RingPoint {
    Eigen::Vector3d x;
    double range = 0, azimuth = 0;
    float time_offset_s = 0;
    float intensity = 0;
    float c = 0;
    float contrast = 0;  // > 0: a paint point, intensity / local background
    bool excluded = false, picked = false;
  };
  void extract_ring(std::uint16_t ring, FeatureSet& out);
  void compute_smoothness(double step);
  void mark_guards(double step);
  void mark_paint(double step);
  void collect_paint(double step, std::uint16_t ring, FeatureSet& out);
  void select_in_sector(std::size_t begin, std::size_t end, std::uint16_t ring, FeatureSet& out);

  FeatureConfig config_;
  std::vector<std::vector<std::uint32_t>> ring_members_;  // point indices per ring, firing order
  std::vector<RingPoint> ring_;                           // scratch: the ring being processed
  std::vector<std::uint32_t> order_;                      // scratch: a sector sorted by c
  std::vector<double> steps_;                             // scratch: azimuth steps of the ring
  std::vector<float> background_;                         // scratch: intensities around a point
  const std::vector<LidarPoint>* points_ = nullptr;
};

}  // namespace deckloc::est::lo
