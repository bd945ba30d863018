#include "estimation/visual_odometry/stereo_frame.hpp"

#include <algorithm>
#include <cmath>

namespace deckloc::est::vo {

void StereoFrame::build_grid(int cell_px) {
  grid_cell_px = cell_px;
  grid_cols = (width + cell_px - 1) / cell_px;
  grid_rows = (height + cell_px - 1) / cell_px;
  grid.resize(static_cast<std::size_t>(grid_cols * grid_rows));
  for (auto& cell : grid) cell.clear();
  for (std::size_t i = 0; i < left.keypoints.size(); ++i) {
    const cv::Point2f& p = left.keypoints[i].pt;
    const int gx = std::clamp(static_cast<int>(p.x) / cell_px, 0, grid_cols - 1);
    const int gy = std::clamp(static_cast<int>(p.y) / cell_px, 0, grid_rows - 1);
    grid[static_cast<std::size_t>(gy * grid_cols + gx)].push_back(static_cast<int>(i));
  }
}

void StereoFrame::features_in_area(float u, float v, float radius, int min_octave, int max_octave,
                                   std::vector<int>& out) const {
  out.clear();
  if (grid_cols == 0) return;
  const int x0 = std::max(0, static_cast<int>(std::floor((u - radius) / grid_cell_px)));
  const int x1 = std::min(grid_cols - 1, static_cast<int>(std::floor((u + radius) / grid_cell_px)));
  const int y0 = std::max(0, static_cast<int>(std::floor((v - radius) / grid_cell_px)));
  const int y1 = std::min(grid_rows - 1, static_cast<int>(std::floor((v + radius) / grid_cell_px)));
  const float r2 = radius * radius;
  for (int gy = y0; gy <= y1; ++gy) {
    for (int gx = x0; gx <= x1; ++gx) {
      for (const int i : grid[static_cast<std::size_t>(gy * grid_cols + gx)]) {
        const cv::KeyPoint& k = left.keypoints[static_cast<std::size_t>(i)];
        if (k.octave < min_octave || k.octave > max_octave) continue;
        const float du = k.pt.x - u, dv = k.pt.y - v;
        if (du * du + dv * dv <= r2) out.push_back(i);
      }
    }
  }
}

}  // namespace deckloc::est::vo
