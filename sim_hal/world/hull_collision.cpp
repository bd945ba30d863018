#include "sim_hal/world/hull_collision.hpp"

#include <ccd/ccd.h>
#include <ccd/vec3.h>

namespace deckloc::sim::world {
namespace {

// GJK converges in a handful of iterations for boxes; the cap only guards degenerate input.
constexpr unsigned long kGjkMaxIterations = 100;

// libccd support function: the box corner farthest along `direction`.
void box_support(const void* object, const ccd_vec3_t* direction, ccd_vec3_t* out) {
  const auto& box = *static_cast<const OrientedBox*>(object);
  const Eigen::Vector3d d(ccdVec3X(direction), ccdVec3Y(direction), ccdVec3Z(direction));
  Eigen::Vector3d p = box.center_D;
  for (int k = 0; k < 3; ++k) {
    const double side = box.axes_D.col(k).dot(d) >= 0.0 ? 1.0 : -1.0;
    p += side * box.half_extents_m[k] * box.axes_D.col(k);
  }
  ccdVec3Set(out, p.x(), p.y(), p.z());
}

}  // namespace

OrientedBox hull_box_in_deck(const Eigen::Isometry3d& T_D_B, const HullBox& hull) {
  OrientedBox box;
  box.center_D = T_D_B * hull.center_B;
  box.axes_D = T_D_B.rotation();
  box.half_extents_m = hull.half_extents_m;
  return box;
}

bool boxes_intersect(const OrientedBox& a, const OrientedBox& b) {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = box_support;
  ccd.support2 = box_support;
  ccd.max_iterations = kGjkMaxIterations;
  return ccdGJKIntersect(&a, &b, &ccd) != 0;
}

}  // namespace deckloc::sim::world
