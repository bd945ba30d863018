#pragma once
// Bounded pools of keyframes and map points, allocated once at construction. Keyframes form a
// sliding window (ring); each map point belongs to the keyframe that created it and is freed with
// it, so the local map never grows. Ids are slot indices plus a generation counter, so an id held
// across an eviction (e.g. by a bundle adjustment running elsewhere) is recognised as stale.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace deckloc::est::vo {

using Descriptor = std::array<std::uint8_t, 32>;

struct MapPoint {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  Descriptor descriptor{};
  int octave = 0;               // level it was seen at when created
  double ref_distance_m = 0.0;  // distance from the creating camera (for scale prediction)
  int keyframe_slot = -1;       // owner
  std::uint32_t generation = 0;
  bool used = false;
  int visible = 0, found = 0;   // projected into a frame / matched as an inlier there
  int last_searched_frame = -1;
};

struct KeyframeObservation {
  int point = -1;
  std::uint32_t generation = 0;
  double u = 0, v = 0, u_right = -1.0;
  double sigma_px = 1.0;
};

struct Keyframe {
  bool used = false;
  long sequence = 0;  // insertion order
  int frame_index = 0;
  double stamp_s = 0.0;
  Eigen::Isometry3d T_w_c = Eigen::Isometry3d::Identity();
  std::vector<int> created_points;               // slots owned
  std::vector<KeyframeObservation> observations;  // all points it sees (tracked and created)
  int reference_inliers = 0;  // inliers of the first frame tracked against it (0 = not yet)
};

class LocalMap {
 public:
  LocalMap(int max_keyframes, int max_map_points);

  // Takes the next keyframe slot, evicting the oldest keyframe and its points when full.
  int add_keyframe();
  // A free point slot owned by keyframe `kf`, or -1 when the pool is exhausted.
  int add_point(int kf);
  void clear();

  bool valid(int point, std::uint32_t generation) const {
    return point >= 0 && point < static_cast<int>(points_.size()) && points_[static_cast<std::size_t>(point)].used &&
           points_[static_cast<std::size_t>(point)].generation == generation;
  }
  MapPoint& point(int i) { return points_[static_cast<std::size_t>(i)]; }
  const MapPoint& point(int i) const { return points_[static_cast<std::size_t>(i)]; }
  Keyframe& keyframe(int i) { return keyframes_[static_cast<std::size_t>(i)]; }
  const Keyframe& keyframe(int i) const { return keyframes_[static_cast<std::size_t>(i)]; }
  int keyframe_capacity() const { return static_cast<int>(keyframes_.size()); }
  int point_capacity() const { return static_cast<int>(points_.size()); }
  int keyframe_count() const;
  int point_count() const { return point_capacity() - static_cast<int>(free_points_.size()); }
  // Used keyframe slots, oldest first.
  std::vector<int> keyframes_oldest_first() const;

 private:
  void evict(int kf);

  std::vector<Keyframe> keyframes_;
  std::vector<MapPoint> points_;
  std::vector<int> free_points_;
  long next_sequence_ = 0;
};

}  // namespace deckloc::est::vo
