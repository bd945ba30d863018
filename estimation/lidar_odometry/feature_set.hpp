#pragma once
// The features of one sweep: edge points E_k and planar points H_k (§3.2.1) chosen to be matched,
// and the larger "target" sets (every edge or planar candidate) that the next sweep and the local
// map match against. Beyond the paper: paint points, returns much brighter than the surface around
// them on their ring (deck markings). They lie on the painted lines, which a flat deck otherwise
// hides from the geometry, and are matched point-to-line against the local map.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace deckloc::est::lo {

struct Feature {
  Eigen::Vector3d raw = Eigen::Vector3d::Zero();  // as measured: lidar frame at the capture time
  Eigen::Vector3d p = Eigen::Vector3d::Zero();    // deskewed: lidar frame at the sweep start
  float time_offset_s = 0.f;
  float smoothness = 0.f;      // c of eq. 13
  float contrast = 0.f;        // paint points: intensity over the ring's local background
  std::uint16_t ring = 0;
};

struct FeatureSet {
  std::vector<Feature> edges;          // E_k: the sharpest edge points per sector
  std::vector<Feature> planes;         // H_k: the flattest planar points per sector
  std::vector<Feature> edge_targets;   // every edge candidate
  std::vector<Feature> plane_targets;  // every planar candidate
  std::vector<Feature> paint_targets;  // every paint candidate (the map's input and its source)
  // Every list, for what treats all features alike (deskew, clearing).
  std::array<std::vector<Feature>*, 5> lists() {
    return {&edges, &planes, &edge_targets, &plane_targets, &paint_targets};
  }
  void clear() {
    for (std::vector<Feature>* list : lists()) list->clear();
  }
};

}  // namespace deckloc::est::lo
