#pragma once
// The deck world the simulator's sensors see: geometry, materials and the moving sea, all
// declared in a scene file (config/scenes/*.yaml). Camera renderer and lidar ray-caster cast
// rays into the same DeckWorld, so image brightness and lidar intensity come from the same
// surfaces. Coordinates are the deck frame D (DESIGN.md: x to the bow, y to port, z up, origin
// fixed on the deck); everything but the sea is static in D.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace deckloc::sim {

// What a surface is, for the sensors and for honest tests (e.g. "ratio of features on the sea").
enum class SurfaceKind : std::uint8_t {
  kDeck,       // non-skid deck surface
  kPaint,      // painted lines and marks on the deck
  kStructure,  // island superstructure, deck edge equipment
  kObject,     // crates, tow tractors
  kCrew,       // deck crew
  kAircraft,   // parked aircraft
  kSea,        // moving water: its features are outliers for odometry
};

// Optical and lidar properties of a surface. Brightness and reflectivity are correlated the way
// paint and metal are (white paint bright and highly reflective, non-skid dark and dull).
struct SurfaceMaterial {
  std::string name;
  SurfaceKind kind = SurfaceKind::kDeck;
  float albedo = 0.3f;          // [0, 1] diffuse gray level under unit light
  float reflectivity = 0.2f;    // [0, 1] lidar reflectivity at normal incidence
  float texture_contrast = 0.f; // [0, 1] amplitude of the procedural texture around albedo
  float texture_scale_m = 1.f;  // > 0 coarsest texture wavelength in metres
  float specular = 0.f;         // [0, 1] glare strength (wet deck, canopy glass)
};

// The sea at one instant, in the deck frame: the mean water surface is the plane
// n . p + d = 0 (n up-ish, tilted by the ship's roll and pitch, shifted by heave), and the water
// pattern drifts with the ship's speed through the water.
struct SeaSurface {
  Eigen::Vector3d normal_D = Eigen::Vector3d::UnitZ();
  double offset_m = 18.0;          // d: the deck stands ~18 m above the water
  double time_s = 0.0;             // for the moving wave pattern
  Eigen::Vector2d flow_D{-10.0, 0.0};  // water velocity relative to the deck, m/s
};

struct RayHit {
  double range_m = 0.0;             // along the (unit) ray direction
  Eigen::Vector3d point_D = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_D = Eigen::Vector3d::UnitZ();  // facing the ray origin
  std::uint16_t material = 0;       // index into DeckWorld::materials()
  std::uint32_t object = 0;         // index into DeckWorld::objects(); kNoObject for deck/sea
  // Surface coordinates in metres for procedural textures (deck: x, y; walls: along-face axes;
  // sea: x, y in the water frame, already moved by the flow).
  Eigen::Vector2d surface_uv_m = Eigen::Vector2d::Zero();
};

inline constexpr std::uint32_t kNoObject = 0xFFFFFFFF;

// A named solid placed on the deck (for collision checks and for messages naming it).
struct WorldObject {
  std::string name;  // e.g. "crate_3", "island", "parked_aircraft_2"
  SurfaceKind kind = SurfaceKind::kObject;
  Eigen::Vector3d min_D = Eigen::Vector3d::Zero();  // axis-aligned bounds in D (for queries)
  Eigen::Vector3d max_D = Eigen::Vector3d::Zero();
};

// The footprint of the aircraft's hull for collision checks: a box in the body frame.
struct HullBox {
  Eigen::Vector3d half_extents_m{8.0, 6.5, 2.5};
  Eigen::Vector3d center_B{0.0, 0.0, 2.5};
};

class DeckWorld {
 public:
  // Loads and validates a scene file; throws std::runtime_error naming file, key and value.
  static std::unique_ptr<DeckWorld> load(const std::string& scene_file);
  virtual ~DeckWorld() = default;

  // Casts one ray (origin and unit direction in D). Returns false when it hits nothing within
  // max_range_m (sky). Thread-safe: renderer and lidar cast from several threads at once.
  virtual bool cast(const Eigen::Vector3d& origin_D, const Eigen::Vector3d& direction_D,
                    double max_range_m, const SeaSurface& sea, RayHit& hit) const = 0;

  virtual const std::vector<SurfaceMaterial>& materials() const = 0;
  virtual const std::vector<WorldObject>& objects() const = 0;

  // Deck extents in D, for path checks and the sea boundary.
  virtual Eigen::AlignedBox2d deck_outline() const = 0;

  // The first object the hull touches when placed at each of the poses (T_D_B), or empty if
  // none: checked with libccd (GJK) between the hull box and each object's convex parts.
  virtual std::string first_collision(const std::vector<Eigen::Isometry3d>& hull_poses_D,
                                      const HullBox& hull) const = 0;
};

}  // namespace deckloc::sim
