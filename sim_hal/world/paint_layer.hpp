#pragma once
// The painted marks on the deck top as a 2D layer: which material is painted at (x, y).
// Patches are binned into a uniform grid of cells by their bounding boxes, so a lookup tests
// only the few patches whose boxes cover that cell.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "sim_hal/world/scene_description.hpp"

namespace deckloc::sim::world {

class PaintLayer {
 public:
  PaintLayer(std::vector<PaintPatch> patches, double cell_size_m);

  // The material painted at p, the last listed patch winning where several overlap (it was
  // painted over the others); nullopt on bare deck.
  std::optional<std::uint16_t> material_at(const Eigen::Vector2d& p) const;

 private:
  std::optional<std::size_t> cell_of(const Eigen::Vector2d& p) const;

  std::vector<PaintPatch> patches_;
  double cell_size_m_;
  Eigen::AlignedBox2d bounds_;
  Eigen::Index columns_ = 0;
  Eigen::Index rows_ = 0;
  std::vector<std::vector<std::uint32_t>> cells_;  // patch indices, ascending
};

}  // namespace deckloc::sim::world
