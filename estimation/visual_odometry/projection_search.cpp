#include "estimation/visual_odometry/projection_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <opencv2/core/hal/hal.hpp>

namespace deckloc::est::vo {

int FrameMatches::count() const {
  return static_cast<int>(std::count_if(point.begin(), point.end(), [](int p) { return p != kNoMapPoint; }));
}

int search_by_projection(LocalMap& map, const std::vector<int>& candidates, const StereoFrame& frame,
                         const StereoIntrinsics& K, const Eigen::Isometry3d& T_w_c, double radius_px,
                         const ProjectionSearchConfig& config, int frame_index, bool count_visible,
                         FrameMatches& matches) {
  const Eigen::Isometry3d T_c_w = T_w_c.inverse();
  const int levels = static_cast<int>(frame.left.level_scale.size());
  const double log_scale = std::log(frame.left.level_scale.size() > 1 ? frame.left.level_scale[1] : 1.2);
  // Points already matched in this frame are skipped.
  std::vector<char> taken(static_cast<std::size_t>(map.point_capacity()), 0);
  for (const int p : matches.point)
    if (p != kNoMapPoint) taken[static_cast<std::size_t>(p)] = 1;
  std::vector<int> area;
  int added = 0;
  for (const int p : candidates) {
    if (taken[static_cast<std::size_t>(p)]) continue;
    MapPoint& mp = map.point(p);
    if (!mp.used) continue;
    const Eigen::Vector3d p_c = T_c_w * mp.p_w;
    if (p_c.z() < 0.1) continue;
    const Eigen::Vector3d uvr = K.project(p_c);
    if (uvr.x() < 0 || uvr.y() < 0 || uvr.x() >= frame.width || uvr.y() >= frame.height) continue;
    if (count_visible && mp.last_searched_frame != frame_index) {
      ++mp.visible;
      mp.last_searched_frame = frame_index;
    }
    // Level predicted from the change of distance since the point was created.
    const double dist = p_c.norm();
    int level = mp.octave;
    if (mp.ref_distance_m > 0.0 && levels > 1)
      level = static_cast<int>(std::lround(mp.octave + std::log(mp.ref_distance_m / dist) / log_scale));
    level = std::clamp(level, 0, levels - 1);
    const double scale = frame.left.level_scale[static_cast<std::size_t>(level)];
    const double r = radius_px * scale;
    frame.features_in_area(static_cast<float>(uvr.x()), static_cast<float>(uvr.y()), static_cast<float>(r),
                           level - 1, level + 1, area);
    int best = std::numeric_limits<int>::max(), second = best, best_i = -1;
    for (const int i : area) {
      const std::size_t ui = static_cast<std::size_t>(i);
      if (frame.u_right[ui] >= 0.0f && std::abs(frame.u_right[ui] - uvr.z()) > r) continue;
      const int d = cv::hal::normHamming(mp.descriptor.data(), frame.left.descriptors.ptr<std::uint8_t>(i), 32);
      if (d < best) { second = best; best = d; best_i = i; }
      else if (d < second) { second = d; }
    }
    if (best_i < 0 || best > config.max_hamming) continue;
    if (second != std::numeric_limits<int>::max() && best >= config.ratio * second) continue;
    const std::size_t ui = static_cast<std::size_t>(best_i);
    if (matches.point[ui] != kNoMapPoint) {
      if (matches.distance[ui] <= best) continue;
      taken[static_cast<std::size_t>(matches.point[ui])] = 0;
      --added;
    }
    matches.point[ui] = p;
    matches.generation[ui] = mp.generation;
    matches.distance[ui] = best;
    taken[static_cast<std::size_t>(p)] = 1;
    ++added;
  }
  return added;
}

}  // namespace deckloc::est::vo
