#pragma once
// A test double of DeckWorld with analytic ray casts: an infinite-in-spirit flat deck (z = 0
// inside its outline), painted markers on it (rotated squares), optional axis-aligned boxes, and
// the sea plane below it. Header-only and used only by tests and benchmarks, so sensor code can
// be checked against exact geometry without waiting for (or trusting) the Embree world.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "sim_hal/world/deck_world.hpp"

namespace deckloc::sim::testing {

struct PaintedSquare {
  Eigen::Vector2d center_D = Eigen::Vector2d::Zero();
  double half_side_m = 0.5;
  double yaw_rad = 0.0;  // rotation of its sides from D's x, y axes
};

class FlatDeckWorld : public DeckWorld {
 public:
  enum Material : std::uint16_t { kDeckMaterial, kPaintMaterial, kCrateMaterial, kSeaMaterial };

  FlatDeckWorld() {
    materials_ = {
        {"non_skid", SurfaceKind::kDeck, 0.25f, 0.15f, 1.0f, 1.0f, 0.0f},
        {"white_paint", SurfaceKind::kPaint, 0.85f, 0.70f, 0.05f, 0.5f, 0.0f},
        {"crate", SurfaceKind::kObject, 0.50f, 0.40f, 0.3f, 0.5f, 0.0f},
        {"sea", SurfaceKind::kSea, 0.08f, 0.03f, 0.5f, 4.0f, 0.6f},
    };
  }

  Eigen::AlignedBox2d outline{Eigen::Vector2d(-150.0, -40.0), Eigen::Vector2d(150.0, 40.0)};
  std::vector<PaintedSquare> markers;

  void add_box(const std::string& name, const Eigen::Vector3d& min_D, const Eigen::Vector3d& max_D) {
    objects_.push_back({name, SurfaceKind::kObject, min_D, max_D});
  }

  bool cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range_m,
            const SeaSurface& sea, RayHit& hit) const override {
    double best = max_range_m;
    bool found = false;
    for (std::uint32_t i = 0; i < objects_.size(); ++i) found |= cast_box(i, o, d, best, hit);
    if (d.z() < 0.0 && o.z() > 0.0) {
      const double t = -o.z() / d.z();
      const Eigen::Vector3d p = o + t * d;
      if (t < best && outline.contains(p.head<2>())) {
        best = t;
        found = true;
        hit = make_hit(t, p, Eigen::Vector3d::UnitZ(), paint_at(p) ? kPaintMaterial : kDeckMaterial,
                       kNoObject, p.head<2>());
      }
    }
    const double denom = sea.normal_D.dot(d);
    if (denom < 0.0) {
      const double t = -(sea.normal_D.dot(o) + sea.offset_m) / denom;
      const Eigen::Vector3d p = o + t * d;
      if (t > 0.0 && t < best && !outline.contains(p.head<2>())) {
        best = t;
        found = true;
        hit = make_hit(t, p, sea.normal_D, kSeaMaterial, kNoObject,
                       p.head<2>() - sea.flow_D * sea.time_s);
      }
    }
    return found;
  }

  const std::vector<SurfaceMaterial>& materials() const override { return materials_; }
  const std::vector<WorldObject>& objects() const override { return objects_; }
  Eigen::AlignedBox2d deck_outline() const override { return outline; }
  std::string first_collision(const std::vector<Eigen::Isometry3d>&, const HullBox&) const override {
    throw std::logic_error("FlatDeckWorld: collisions are not part of this test double");
  }

  bool paint_at(const Eigen::Vector3d& p) const {
    for (const PaintedSquare& m : markers) {
      const Eigen::Vector2d q = Eigen::Rotation2Dd(-m.yaw_rad) * (p.head<2>() - m.center_D);
      if (std::abs(q.x()) <= m.half_side_m && std::abs(q.y()) <= m.half_side_m) return true;
    }
    return false;
  }

 private:
  static RayHit make_hit(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                         std::uint16_t material, std::uint32_t object, const Eigen::Vector2d& uv) {
    RayHit h;
    h.range_m = t;
    h.point_D = p;
    h.normal_D = n;
    h.material = material;
    h.object = object;
    h.surface_uv_m = uv;
    return h;
  }

  // Slab test; the entry face gives the normal (toward the origin) and the along-face uv axes.
  bool cast_box(std::uint32_t index, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                double& best, RayHit& hit) const {
    const WorldObject& box = objects_[index];
    double t_near = -std::numeric_limits<double>::infinity(), t_far = best;
    int axis = -1;
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0.0) {
        if (o[a] < box.min_D[a] || o[a] > box.max_D[a]) return false;
        continue;
      }
      double t0 = (box.min_D[a] - o[a]) / d[a], t1 = (box.max_D[a] - o[a]) / d[a];
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > t_near) { t_near = t0; axis = a; }
      t_far = std::min(t_far, t1);
    }
    if (axis < 0 || t_near > t_far || t_near <= 0.0 || t_near >= best) return false;
    const Eigen::Vector3d p = o + t_near * d;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[axis] = d[axis] > 0.0 ? -1.0 : 1.0;
    const int u_axis = axis == 0 ? 1 : 0, v_axis = axis == 2 ? 1 : 2;
    best = t_near;
    hit = make_hit(t_near, p, n, kCrateMaterial, index, Eigen::Vector2d(p[u_axis], p[v_axis]));
    return true;
  }

  std::vector<SurfaceMaterial> materials_;
  std::vector<WorldObject> objects_;
};

}  // namespace deckloc::sim::testing
