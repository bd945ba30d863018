#pragma once
// The synthetic world: an unbounded flat ground plane (z = 0) with a band-limited procedural
// texture, and a few boxes standing on it beside the vehicle's path. Both the camera renderer and
// the lidar caster query it with rays, so the two sensors see exactly the same geometry and
// albedo, which is what online camera-lidar calibration needs.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "sim_hal/synthetic/procedural_texture.hpp"
#include "sim_hal/synthetic/synthetic_trajectory.hpp"

namespace deckloc::sim {

struct BoxObstacle {
  Eigen::Vector2d center_xy = Eigen::Vector2d::Zero();  // world frame, metres
  double yaw = 0.0;                                     // about world z, radians
  Eigen::Vector3d size = Eigen::Vector3d::Ones();       // edge lengths; stands on z = 0
  double albedo_offset = 0.0;                           // added to the box texture's albedo
};

// Boxes have finer, stripe-less texture than the ground.
inline TextureOptions default_box_texture() {
  TextureOptions t;
  t.mean_albedo = 0.55;
  t.noise_amplitude = 0.35;
  t.coarsest_cell_m = 0.5;
  t.octaves = 4;
  t.stripe_period_u_m = 0.0;
  t.stripe_period_v_m = 0.0;
  return t;
}

struct SceneOptions {
  int box_count = 6;            // >= 0
  double box_min_size_m = 0.8;  // each edge drawn uniformly in [min, max]
  double box_max_size_m = 2.5;
  double box_min_clearance_m = 1.5;  // free gap between the path and a box's bounding circle
  double box_max_clearance_m = 6.0;
  double box_first_distance_m = 4.0;  // boxes stand from here along the path ...
  double box_beyond_end_m = 15.0;     // ... to this far past its end, so the last frames see some
  double box_albedo_spread = 0.2;     // per-box albedo offset drawn in [-spread, spread]
  TextureOptions ground;
  TextureOptions box_texture = default_box_texture();
};

struct SyntheticRayHit {
  double distance = 0.0;                              // along the unit ray direction, metres
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // world frame, unit
  double u = 0.0, v = 0.0;                            // texture coordinates on the surface, metres
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();  // world directions of u and v on the surface
  Eigen::Vector3d v_axis = Eigen::Vector3d::UnitY();
  int box = -1;  // index into boxes(), -1 for the ground
};

class SceneView;

class SyntheticScene {
 public:
  // Places the boxes along `trajectory` from `seed`; path_length_m is how far the vehicle drives.
  SyntheticScene(const SceneOptions& options, std::uint64_t seed,
                 const SyntheticTrajectory& trajectory, double path_length_m);

  // The scene seen from one ray origin (a camera centre, a lidar at one azimuth step). When every
  // ray the caller will cast has a positive component along `forward` (a camera's optical axis,
  // a lidar column's horizontal direction), boxes entirely behind the origin are left out.
  SceneView view_from(const Eigen::Vector3d& origin,
                      const std::optional<Eigen::Vector3d>& forward = std::nullopt) const;
  // Surface albedo in [0, 1] at a hit, averaged over the footprint (the band limit).
  double albedo(const SyntheticRayHit& hit, const TextureFootprint& footprint) const;

  const std::vector<BoxObstacle>& boxes() const { return boxes_; }
  static constexpr double kGroundHeightM = 0.0;

  struct PlacedBox {  // a box with what ray tests need precomputed
    double cos_yaw, sin_yaw;
    Eigen::Vector3d half_size;
    Eigen::Vector3d center;     // world frame, at half height
    double bounding_radius_sq;  // squared radius of the sphere around the box
  };

 private:
  void place_boxes(const SceneOptions& options, std::uint64_t seed,
                   const SyntheticTrajectory& trajectory, double path_length_m);

  ProceduralTexture ground_texture_;
  ProceduralTexture box_texture_;
  std::vector<BoxObstacle> boxes_;
  std::vector<PlacedBox> placed_;
};

// Casting the many rays of an image (or of a lidar column) from one origin: everything that
// depends only on the origin (its position relative to each box) is computed once here, so each
// ray pays only for its direction. Valid while the scene lives.
class SceneView {
 public:
  // Finds the nearest surface the ray hits within max_distance_m and fills `hit`; false when the
  // ray escapes (sky). An out-parameter because this runs once per pixel: `hit` is reused.
  bool intersect(const Eigen::Vector3d& unit_dir, double max_distance_m, SyntheticRayHit& hit) const;

  // For a fan of rays lying in one plane through the origin (an image row, a lidar column):
  // until the next call, only boxes whose bounding sphere reaches that plane are tested. Never
  // allocates.
  void restrict_to_plane(const Eigen::Vector3d& unit_normal);

 private:
  friend class SyntheticScene;
  struct BoxSeen {
    const SyntheticScene::PlacedBox* box;
    int index;                  // into SyntheticScene::boxes()
    Eigen::Vector3d to_center;  // box centre - origin, world frame
    double to_center_sq;
    Eigen::Vector3d origin_in_box;  // the origin in the box frame (centred, axes along edges)
  };
  bool intersect_box(const BoxSeen& seen, const Eigen::Vector3d& unit_dir, double max_distance_m,
                     SyntheticRayHit& hit) const;

  Eigen::Vector3d origin_;
  std::vector<BoxSeen> boxes_;   // all boxes not behind the origin
  std::vector<BoxSeen> active_;  // those reaching the current ray plane; all when unrestricted
};

}  // namespace deckloc::sim
