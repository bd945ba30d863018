#include "sim_hal/world/sea_hit.hpp"

#include <cmath>

namespace deckloc::sim::world {
namespace {

// |n . direction| below this is a ray grazing the water: it meets it beyond any sensor range.
constexpr double kGrazingCosine = 1e-9;

}  // namespace

std::optional<RayHit> intersect_sea(const SeaSurface& sea, const Eigen::Vector3d& origin_D,
                                    const Eigen::Vector3d& direction_D, double max_range_m,
                                    std::uint16_t sea_material) {
  const double norm = sea.normal_D.norm();
  const Eigen::Vector3d normal = sea.normal_D / norm;  // also scales the offset d below
  const double cosine = normal.dot(direction_D);
  if (std::abs(cosine) < kGrazingCosine) return std::nullopt;
  const double range = -(normal.dot(origin_D) + sea.offset_m / norm) / cosine;
  if (!(range > 0.0) || range > max_range_m) return std::nullopt;

  RayHit hit;
  hit.range_m = range;
  hit.point_D = origin_D + range * direction_D;
  hit.normal_D = cosine < 0.0 ? normal : Eigen::Vector3d(-normal);
  hit.material = sea_material;
  hit.object = kNoObject;
  hit.surface_uv_m = hit.point_D.head<2>() - sea.flow_D * sea.time_s;
  return hit;
}

}  // namespace deckloc::sim::world
