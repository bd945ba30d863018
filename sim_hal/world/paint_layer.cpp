#include "sim_hal/world/paint_layer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace deckloc::sim::world {

PaintLayer::PaintLayer(std::vector<PaintPatch> patches, double cell_size_m)
    : patches_(std::move(patches)), cell_size_m_(cell_size_m) {
  if (!(cell_size_m_ > 0.0)) throw std::invalid_argument("PaintLayer: cell size must be > 0");
  for (const PaintPatch& patch : patches_) bounds_.extend(bounds_of(patch.outline_ccw));
  if (patches_.empty()) return;
  const Eigen::Vector2d size = bounds_.sizes();
  columns_ = static_cast<Eigen::Index>(std::floor(size.x() / cell_size_m_)) + 1;
  rows_ = static_cast<Eigen::Index>(std::floor(size.y() / cell_size_m_)) + 1;
  cells_.resize(static_cast<std::size_t>(columns_ * rows_));
  for (std::size_t i = 0; i < patches_.size(); ++i) {
    const Eigen::AlignedBox2d box = bounds_of(patches_[i].outline_ccw);
    const Eigen::Vector2d lo = (box.min() - bounds_.min()) / cell_size_m_;
    const Eigen::Vector2d hi = (box.max() - bounds_.min()) / cell_size_m_;
    for (auto row = static_cast<Eigen::Index>(lo.y()); row <= static_cast<Eigen::Index>(hi.y()); ++row) {
      for (auto col = static_cast<Eigen::Index>(lo.x()); col <= static_cast<Eigen::Index>(hi.x()); ++col) {
        cells_[static_cast<std::size_t>(row * columns_ + col)].push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
}

std::optional<std::size_t> PaintLayer::cell_of(const Eigen::Vector2d& p) const {
  if (patches_.empty() || !bounds_.contains(p)) return std::nullopt;
  const Eigen::Vector2d cell = (p - bounds_.min()) / cell_size_m_;
  const auto col = std::min(static_cast<Eigen::Index>(cell.x()), columns_ - 1);
  const auto row = std::min(static_cast<Eigen::Index>(cell.y()), rows_ - 1);
  return static_cast<std::size_t>(row * columns_ + col);
}

std::optional<std::uint16_t> PaintLayer::material_at(const Eigen::Vector2d& p) const {
  const std::optional<std::size_t> cell = cell_of(p);
  if (!cell) return std::nullopt;
  const std::vector<std::uint32_t>& candidates = cells_[*cell];
  for (auto it = candidates.rbegin(); it != candidates.rend(); ++it) {
    const PaintPatch& patch = patches_[*it];
    if (convex_contains(patch.outline_ccw, p)) return patch.material;
  }
  return std::nullopt;
}

}  // namespace deckloc::sim::world
