#include "estimation/visual_odometry/local_map.hpp"

#include <algorithm>

namespace deckloc::est::vo {

LocalMap::LocalMap(int max_keyframes, int max_map_points)
    : keyframes_(static_cast<std::size_t>(std::max(2, max_keyframes))),
      points_(static_cast<std::size_t>(std::max(1, max_map_points))) {
  free_points_.reserve(points_.size());
  for (int i = static_cast<int>(points_.size()) - 1; i >= 0; --i) free_points_.push_back(i);
  for (Keyframe& kf : keyframes_) {
    kf.created_points.reserve(points_.size() / keyframes_.size() + 1);
    kf.observations.reserve(points_.size() / 2);
  }
}

void LocalMap::clear() {
  for (int k = 0; k < keyframe_capacity(); ++k)
    if (keyframes_[static_cast<std::size_t>(k)].used) evict(k);
}

int LocalMap::keyframe_count() const {
  return static_cast<int>(std::count_if(keyframes_.begin(), keyframes_.end(), [](const Keyframe& k) { return k.used; }));
}

std::vector<int> LocalMap::keyframes_oldest_first() const {
  std::vector<int> slots;
  for (int k = 0; k < keyframe_capacity(); ++k)
    if (keyframes_[static_cast<std::size_t>(k)].used) slots.push_back(k);
  std::sort(slots.begin(), slots.end(), [&](int a, int b) {
    return keyframes_[static_cast<std::size_t>(a)].sequence < keyframes_[static_cast<std::size_t>(b)].sequence;
  });
  return slots;
}

void LocalMap::evict(int kf) {
  Keyframe& k = keyframes_[static_cast<std::size_t>(kf)];
  for (const int p : k.created_points) {
    MapPoint& mp = points_[static_cast<std::size_t>(p)];
    mp.used = false;
    ++mp.generation;
    free_points_.push_back(p);
  }
  k.created_points.clear();
  k.observations.clear();
  k.used = false;
}

int LocalMap::add_keyframe() {
  int slot = -1;
  for (int k = 0; k < keyframe_capacity(); ++k)
    if (!keyframes_[static_cast<std::size_t>(k)].used) { slot = k; break; }
  if (slot < 0) {
    slot = keyframes_oldest_first().front();
    evict(slot);
  }
  Keyframe& k = keyframes_[static_cast<std::size_t>(slot)];
  k.used = true;
  k.sequence = next_sequence_++;
  k.reference_inliers = 0;
  return slot;
}

int LocalMap::add_point(int kf) {
  if (free_points_.empty()) return -1;
  const int p = free_points_.back();
  free_points_.pop_back();
  MapPoint& mp = points_[static_cast<std::size_t>(p)];
  const std::uint32_t generation = mp.generation;
  mp = MapPoint{};
  mp.generation = generation;
  mp.used = true;
  mp.keyframe_slot = kf;
  keyframes_[static_cast<std::size_t>(kf)].created_points.push_back(p);
  return p;
}

}  // namespace deckloc::est::vo
