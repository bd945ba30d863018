#include "sim_hal/synthetic/synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim {

namespace {

// Independent random streams drawn from the one user seed.
constexpr std::uint64_t kGroundTextureStream = 1;
constexpr std::uint64_t kBoxTextureStream = 2;
constexpr std::uint64_t kBoxPlacementStream = 3;
// Each box reads the shared box texture at its own place, so no two boxes look alike.
constexpr double kBoxTextureShiftM = 97.0;
constexpr double kHalfPi = 1.5707963267948966;
// A ray direction component below this is treated as parallel to the slab or plane.
constexpr double kParallelEpsilon = 1e-12;

// Most rays pass far from most boxes; a test against the bounding sphere rejects them at a
// fraction of the cost of the slab test.
bool misses_bounding_sphere(const Eigen::Vector3d& to_center, double to_center_sq, double radius_sq,
                            const Eigen::Vector3d& unit_dir, double max_distance_m) {
  const double along = to_center.dot(unit_dir);
  const double miss_sq = to_center_sq - along * along;
  if (miss_sq > radius_sq) return true;
  const double half_chord = std::sqrt(radius_sq - miss_sq);
  return along + half_chord <= 0.0 || along - half_chord >= max_distance_m;
}

// World direction -> box frame: the inverse yaw rotation.
Eigen::Vector3d into_box_frame(const SyntheticScene::PlacedBox& box, const Eigen::Vector3d& w) {
  return {box.cos_yaw * w.x() + box.sin_yaw * w.y(), -box.sin_yaw * w.x() + box.cos_yaw * w.y(),
          w.z()};
}

// Box frame axis -> world direction.
Eigen::Vector3d box_axis_in_world(const SyntheticScene::PlacedBox& box, int axis) {
  if (axis == 0) return {box.cos_yaw, box.sin_yaw, 0.0};
  if (axis == 1) return {-box.sin_yaw, box.cos_yaw, 0.0};
  return Eigen::Vector3d::UnitZ();
}

}  // namespace

SyntheticScene::SyntheticScene(const SceneOptions& options, std::uint64_t seed,
                               const SyntheticTrajectory& trajectory, double path_length_m)
    : ground_texture_(options.ground, derive_seed(seed, kGroundTextureStream)),
      box_texture_(options.box_texture, derive_seed(seed, kBoxTextureStream)) {
  place_boxes(options, seed, trajectory, path_length_m);
}

void SyntheticScene::place_boxes(const SceneOptions& options, std::uint64_t seed,
                                 const SyntheticTrajectory& trajectory, double path_length_m) {
  SplitMix64 rng(derive_seed(seed, kBoxPlacementStream));
  for (int i = 0; i < options.box_count; ++i) {
    BoxObstacle box;
    const double along =
        rng.uniform(options.box_first_distance_m, path_length_m + options.box_beyond_end_m);
    const double side = rng.uniform() < 0.5 ? 1.0 : -1.0;
    for (int axis = 0; axis < 3; ++axis) {
      box.size[axis] = rng.uniform(options.box_min_size_m, options.box_max_size_m);
    }
    const double bounding_radius = 0.5 * std::hypot(box.size.x(), box.size.y());
    const double clearance = rng.uniform(options.box_min_clearance_m, options.box_max_clearance_m);
    const Eigen::Isometry3d T_world_path = trajectory.T_world_body_at_distance(along);
    const Eigen::Vector3d left = T_world_path.linear().col(1);
    const Eigen::Vector3d center =
        T_world_path.translation() + side * (bounding_radius + clearance) * left;
    box.center_xy = center.head<2>();
    box.yaw = rng.uniform(0.0, kHalfPi);  // a box is symmetric under quarter turns
    box.albedo_offset = rng.uniform(-options.box_albedo_spread, options.box_albedo_spread);
    boxes_.push_back(box);
    const Eigen::Vector3d half_size = 0.5 * box.size;
    placed_.push_back({std::cos(box.yaw), std::sin(box.yaw), half_size,
                       Eigen::Vector3d(center.x(), center.y(), half_size.z()),
                       half_size.squaredNorm()});
  }
}

SceneView SyntheticScene::view_from(const Eigen::Vector3d& origin,
                                    const std::optional<Eigen::Vector3d>& forward) const {
  SceneView view;
  view.origin_ = origin;
  view.boxes_.reserve(placed_.size());
  for (std::size_t i = 0; i < placed_.size(); ++i) {
    const PlacedBox& box = placed_[i];
    const Eigen::Vector3d to_center = box.center - origin;
    if (forward) {
      const double ahead = to_center.dot(forward->normalized());
      if (ahead < 0.0 && ahead * ahead > box.bounding_radius_sq) continue;  // wholly behind
    }
    view.boxes_.push_back({&box, static_cast<int>(i), to_center, to_center.squaredNorm(),
                           into_box_frame(box, -to_center)});
  }
  view.active_ = view.boxes_;
  return view;
}

void SceneView::restrict_to_plane(const Eigen::Vector3d& unit_normal) {
  active_.clear();  // keeps its capacity: at most boxes_.size()
  for (const BoxSeen& seen : boxes_) {
    const double off_plane = seen.to_center.dot(unit_normal);
    if (off_plane * off_plane <= seen.box->bounding_radius_sq) active_.push_back(seen);
  }
}

bool SceneView::intersect_box(const BoxSeen& seen, const Eigen::Vector3d& unit_dir,
                              double max_distance_m, SyntheticRayHit& hit) const {
  const SyntheticScene::PlacedBox& box = *seen.box;
  if (misses_bounding_sphere(seen.to_center, seen.to_center_sq, box.bounding_radius_sq, unit_dir,
                             max_distance_m)) {
    return false;
  }
  const Eigen::Vector3d& o = seen.origin_in_box;
  const Eigen::Vector3d r = into_box_frame(box, unit_dir);
  // Slab test: the ray is inside the box between the largest entry and the smallest exit.
  double t_enter = -std::numeric_limits<double>::infinity();
  double t_exit = std::numeric_limits<double>::infinity();
  int enter_axis = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double h = box.half_size[axis];
    if (std::abs(r[axis]) < kParallelEpsilon) {
      if (std::abs(o[axis]) > h) return false;
      continue;
    }
    double t0 = (-h - o[axis]) / r[axis];
    double t1 = (h - o[axis]) / r[axis];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_enter) {
      t_enter = t0;
      enter_axis = axis;
    }
    t_exit = std::min(t_exit, t1);
  }
  if (t_enter > t_exit || t_enter <= 0.0 || t_enter >= max_distance_m) return false;
  const Eigen::Vector3d p = o + t_enter * r;
  // The face entered is normal to enter_axis; its texture runs along the two other axes.
  const int u_axis = enter_axis == 0 ? 1 : 0;
  const int v_axis = enter_axis == 2 ? 1 : 2;
  hit.distance = t_enter;
  hit.normal = (r[enter_axis] > 0.0 ? -1.0 : 1.0) * box_axis_in_world(box, enter_axis);
  hit.u = p[u_axis] + kBoxTextureShiftM * seen.index;
  hit.v = p[v_axis];
  hit.u_axis = box_axis_in_world(box, u_axis);
  hit.v_axis = box_axis_in_world(box, v_axis);
  hit.box = seen.index;
  return true;
}

bool SceneView::intersect(const Eigen::Vector3d& unit_dir, double max_distance_m,
                          SyntheticRayHit& hit) const {
  bool found = false;
  double limit = max_distance_m;
  if (unit_dir.z() < -kParallelEpsilon) {
    const double t = (SyntheticScene::kGroundHeightM - origin_.z()) / unit_dir.z();
    if (t > 0.0 && t < limit) {
      hit.distance = t;
      hit.normal = Eigen::Vector3d::UnitZ();
      hit.u = origin_.x() + t * unit_dir.x();
      hit.v = origin_.y() + t * unit_dir.y();
      hit.u_axis = Eigen::Vector3d::UnitX();
      hit.v_axis = Eigen::Vector3d::UnitY();
      hit.box = -1;
      found = true;
      limit = t;
    }
  }
  for (const BoxSeen& seen : active_) {
    if (intersect_box(seen, unit_dir, limit, hit)) {  // only writes `hit` when nearer
      found = true;
      limit = hit.distance;
    }
  }
  return found;
}

double SyntheticScene::albedo(const SyntheticRayHit& hit, const TextureFootprint& footprint) const {
  if (hit.box < 0) return ground_texture_.albedo(hit.u, hit.v, footprint);
  const double offset = boxes_[static_cast<std::size_t>(hit.box)].albedo_offset;
  return std::clamp(box_texture_.albedo(hit.u, hit.v, footprint) + offset, 0.0, 1.0);
}

}  // namespace deckloc::sim
