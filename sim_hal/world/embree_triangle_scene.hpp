#pragma once
// An Embree device and a committed scene holding one triangle mesh. Built once; intersect() only
// reads the committed scene, which Embree allows from any number of threads at once.
#include <embree3/rtcore.h>

#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "sim_hal/world/triangle_mesh.hpp"

namespace deckloc::sim::world {

class EmbreeTriangleScene {
 public:
  explicit EmbreeTriangleScene(const TriangleMesh& mesh);  // throws std::runtime_error
  ~EmbreeTriangleScene();
  EmbreeTriangleScene(const EmbreeTriangleScene&) = delete;
  EmbreeTriangleScene& operator=(const EmbreeTriangleScene&) = delete;

  struct Hit {
    std::uint32_t triangle = 0;  // index into the mesh's triangles
    float range_m = 0.f;         // Embree's single-precision estimate
  };
  // The nearest triangle along origin + t * direction, 0 <= t <= max_range_m.
  std::optional<Hit> intersect(const Eigen::Vector3d& origin_D, const Eigen::Vector3d& direction_D,
                               double max_range_m) const;

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace deckloc::sim::world
