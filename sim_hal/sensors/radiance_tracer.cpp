#include "sim_hal/sensors/radiance_tracer.hpp"

#include <algorithm>
#include <cmath>

namespace deckloc::sim {

namespace {
// Corners whose edge vectors are this close to parallel (sin^2 of their angle) fit no plane.
constexpr double kMinCornerSinSquared = 1e-8;
constexpr double kSameNormalCos = 1.0 - 1e-6;
constexpr double kMinAxisSquaredNorm = 1e-12;  // the view direction has no length on the surface
}  // namespace

void TraceStats::add(const TraceStats& o) {
  world_casts += o.world_casts;
  planar_blocks += o.planar_blocks;
  sky_blocks += o.sky_blocks;
  cast_blocks += o.cast_blocks;
  interpolated_texture_blocks += o.interpolated_texture_blocks;
}

void TraceScratch::reserve(int image_width, int block_px) {
  const std::size_t corners = static_cast<std::size_t>(image_width / block_px + 2);
  top.resize(corners);
  bottom.resize(corners);
}

// The plane a block lies on and the affine map from a point on it to its surface uv.
struct RadianceTracer::Plane {
  Eigen::Vector3d normal;
  double origin_distance;  // normal . (point on plane - camera origin)
  Eigen::Matrix<double, 2, 3> uv_from_point;
  Eigen::Vector2d uv_offset;
  std::uint16_t material;
};

RadianceTracer::RadianceTracer(const DeckWorld& world, const SeaSurface& sea,
                               const StereoCameraModel& camera, const Eigen::Isometry3d& T_D_camera,
                               const MaterialTextures& textures, const SurfaceShader& shader,
                               const RadianceTracerConfig& config)
    : world_(world), sea_(sea), camera_(camera), textures_(textures), shader_(shader),
      config_(config), origin_D_(T_D_camera.translation()),
      footprint_per_range_(config.texture_filter_px / camera.fx()) {
  // Ray through pixel (x, y): R ((x - cx) / fx, (y - cy) / fy, 1), linear in x and y.
  const Eigen::Matrix3d R = T_D_camera.linear();
  ray_at_origin_px_ = R * Eigen::Vector3d(-camera.cx_px / camera.fx(), -camera.cy_px / camera.fy(), 1.0);
  ray_step_x_ = R.col(0) / camera.fx();
  ray_step_y_ = R.col(1) / camera.fy();
}

Eigen::Vector3d RadianceTracer::ray_D(double x, double y) const {
  return ray_at_origin_px_ + x * ray_step_x_ + y * ray_step_y_;
}

bool RadianceTracer::cast(const Eigen::Vector3d& ray, RayHit& hit) const {
  return world_.cast(origin_D_, ray.normalized(), config_.max_range_m, sea_, hit);
}

int RadianceTracer::cast_corner_row(int y, std::vector<TraceScratch::Corner>& corners) const {
  const int block = config_.cast_block_px;
  const int last_x = camera_.width_px - 1;
  const int count = (camera_.width_px + block - 1) / block + 1;
  for (int i = 0; i < count; ++i) {
    const int x = std::min(i * block, last_x);
    TraceScratch::Corner& corner = corners[static_cast<std::size_t>(i)];
    corner.hit = cast(ray_D(x, y), corner.surface);
  }
  return count;
}

// The pixel's footprint on the surface: range / (f |cos incidence|).
double RadianceTracer::footprint_m(const RayHit& hit, const Eigen::Vector3d& unit_ray) const {
  const double cos_incidence =
      std::max(std::abs(hit.normal_D.dot(unit_ray)), config_.min_incidence_cos);
  return hit.range_m * footprint_per_range_ / cos_incidence;
}

// Radiance of a surface hit: its texture filtered over the pixel's footprint on the surface, then
// lit and seen through the air.
double RadianceTracer::shade_hit(const RayHit& hit, const Eigen::Vector3d& ray) const {
  return shade_hit(hit, ray, nullptr, AlbedoSplit{}, CoarseAlbedo{});
}

// The footprint's long axis is the view direction projected on the surface, mapped into uv;
// it is range / (f |cos|) long and range / f wide.
SurfaceFootprint RadianceTracer::oriented_footprint(const RayHit& hit, const Eigen::Vector3d& unit_ray,
                                                    const Eigen::Matrix<double, 2, 3>& uv_from_point) const {
  SurfaceFootprint f;
  f.minor_m = hit.range_m * footprint_per_range_;
  f.major_m = footprint_m(hit, unit_ray);
  const Eigen::Vector3d along_surface = unit_ray - hit.normal_D.dot(unit_ray) * hit.normal_D;
  f.major_direction_uv = uv_from_point * along_surface;
  if (f.major_direction_uv.squaredNorm() <= kMinAxisSquaredNorm) return SurfaceFootprint::round(f.minor_m);
  return f;
}

double RadianceTracer::shade_hit(const RayHit& hit, const Eigen::Vector3d& ray,
                                 const Eigen::Matrix<double, 2, 3>* uv_from_point,
                                 const AlbedoSplit& split, const CoarseAlbedo& coarse) const {
  const Eigen::Vector3d dir = ray.normalized();
  const SurfaceMaterial& material = textures_.material(hit.material);
  const SurfaceFootprint footprint = uv_from_point ? oriented_footprint(hit, dir, *uv_from_point)
                                                   : SurfaceFootprint::round(footprint_m(hit, dir));
  const double albedo = textures_.albedo(hit.material, hit.surface_uv_m, footprint, split, coarse);
  const double radiance = shader_.surface(albedo, material.specular, hit.point_D, hit.normal_D, dir);
  return shader_.through_air(radiance, hit.range_m, dir);
}

double RadianceTracer::shade_pixel(int x, int y, TraceStats& stats) const {
  const Eigen::Vector3d ray = ray_D(x, y);
  RayHit hit;
  ++stats.world_casts;
  if (!cast(ray, hit)) return shader_.sky(ray.normalized());
  return shade_hit(hit, ray);
}

bool RadianceTracer::fit_plane(const TraceScratch::Corner& c00, const TraceScratch::Corner& c10,
                               const TraceScratch::Corner& c01, const TraceScratch::Corner& c11,
                               Plane& plane) const {
  const RayHit& a = c00.surface;
  for (const TraceScratch::Corner* c : {&c10, &c01, &c11}) {
    const RayHit& h = c->surface;
    if (h.material != a.material || h.object != a.object) return false;
    if (h.normal_D.dot(a.normal_D) < kSameNormalCos) return false;
    if (std::abs(a.normal_D.dot(h.point_D - a.point_D)) > config_.coplanar_tolerance_m) return false;
  }
  // uv = uv_a + [du1 du2] G^-1 [e1 e2]^T (p - p_a), G the Gram matrix of the edges e1, e2.
  const Eigen::Vector3d e1 = c10.surface.point_D - a.point_D;
  const Eigen::Vector3d e2 = c01.surface.point_D - a.point_D;
  Eigen::Matrix2d gram;
  gram << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
  if (gram.determinant() < kMinCornerSinSquared * gram(0, 0) * gram(1, 1)) return false;
  Eigen::Matrix<double, 2, 3> edges;
  edges.row(0) = e1.transpose();
  edges.row(1) = e2.transpose();
  Eigen::Matrix2d duv;
  duv.col(0) = c10.surface.surface_uv_m - a.surface_uv_m;
  duv.col(1) = c01.surface.surface_uv_m - a.surface_uv_m;
  plane.uv_from_point = duv * gram.inverse() * edges;
  plane.uv_offset = a.surface_uv_m - plane.uv_from_point * a.point_D;
  const Eigen::Vector2d uv11 = plane.uv_from_point * c11.surface.point_D + plane.uv_offset;
  if ((uv11 - c11.surface.surface_uv_m).norm() > config_.uv_tolerance_m) return false;
  plane.normal = a.normal_D;
  plane.origin_distance = a.normal_D.dot(a.point_D - origin_D_);
  plane.material = a.material;
  return true;
}

// The split of a planar block's texture into the parts interpolated from its corners and the
// parts evaluated per pixel, judged by the block's largest extent on the surface.
RadianceTracer::BlockTexture RadianceTracer::block_texture(const TraceScratch::Corner& c00,
                                                           const TraceScratch::Corner& c10,
                                                           const TraceScratch::Corner& c01,
                                                           const TraceScratch::Corner& c11) const {
  BlockTexture texture;
  if (config_.coarse_cells_per_block <= 0.0) return texture;
  double largest_footprint_m = 0.0;
  for (const TraceScratch::Corner* c : {&c00, &c10, &c01, &c11}) {
    const Eigen::Vector3d unit_ray = (c->surface.point_D - origin_D_) / c->surface.range_m;
    largest_footprint_m = std::max(largest_footprint_m, footprint_m(c->surface, unit_ray));
  }
  const double block_extent_m = config_.cast_block_px * largest_footprint_m;
  const std::uint16_t material = c00.surface.material;
  texture.split = textures_.split(material, config_.coarse_cells_per_block * block_extent_m);
  if (!texture.split.any()) return texture;
  std::size_t i = 0;
  for (const TraceScratch::Corner* c : {&c00, &c10, &c01, &c11}) {
    texture.corners[i++] = textures_.coarse(material, c->surface.surface_uv_m, texture.split);
  }
  return texture;
}

// Up to kLanes pixels (x, y) ... (x + count - 1, y) of a planar block: the same per pixel as
// shade_hit() with the plane's uv map, with the texture evaluated for the lanes together. Lanes
// past count repeat the last pixel and are not written.
void RadianceTracer::shade_planar_lanes(const Plane& plane, const BlockTexture& texture, int x, int count,
                                        int y, int block_x0, float per_col, float ty, float* out) const {
  using simd::Double4;
  constexpr int kLanes = MaterialTextures::kLanes;
  static_assert(kLanes == simd::kLanes, "texture and shading lanes agree");
  // Per lane what shade_hit() computes for its pixel, in the same order of operations (Eigen's for
  // its 3-vectors), so each lane is bit for bit the scalar path's value.
  using simd::Double2;
  // Lanes are built from their four scalars at once, never written one by one and read back as a
  // vector (that round trip through memory stalls on store forwarding).
  const auto lanes = [](auto&& f) { return Double4{Double2{f(0), f(1)}, Double2{f(2), f(3)}}; };
  const auto pixel_x = [&](int k) { return x + std::min(k, count - 1); };
  const Double4 px = lanes([&](int k) { return static_cast<double>(pixel_x(k)); });
  const double yd = y;
  const simd::Vec3Lanes ray{ray_at_origin_px_.x() + px * ray_step_x_.x() + yd * ray_step_y_.x(),
                            ray_at_origin_px_.y() + px * ray_step_x_.y() + yd * ray_step_y_.y(),
                            ray_at_origin_px_.z() + px * ray_step_x_.z() + yd * ray_step_y_.z()};
  const double n[3] = {plane.normal.x(), plane.normal.y(), plane.normal.z()};
  Double4 n_ray;
  simd::dot(n, ray, n_ray);
  const Double4 s = plane.origin_distance / n_ray;  // ray parameter
  const simd::Vec3Lanes point{origin_D_.x() + s * ray.x, origin_D_.y() + s * ray.y, origin_D_.z() + s * ray.z};
  const Double4 ray_sq = ray.x * ray.x + ray.y * ray.y + ray.z * ray.z;
  const Double4 ray_norm = lanes([&](int k) { return std::sqrt(ray_sq[k]); });
  // Eigen's normalized() leaves a zero vector alone.
  const Double4 norm_divisor = lanes([&](int k) { return ray_sq[k] > 0.0 ? ray_norm[k] : 1.0; });
  const Double4 range = s * ray_norm;
  const simd::Vec3Lanes dir{ray.x / norm_divisor, ray.y / norm_divisor, ray.z / norm_divisor};
  const Eigen::Matrix<double, 2, 3>& M = plane.uv_from_point;
  const Double4 u = M(0, 0) * point.x + M(0, 1) * point.y + M(0, 2) * point.z + plane.uv_offset.x();
  const Double4 v = M(1, 0) * point.x + M(1, 1) * point.y + M(1, 2) * point.z + plane.uv_offset.y();
  // oriented_footprint(): the view direction's part along the surface, mapped into uv.
  Double4 n_dir;
  simd::dot(n, dir, n_dir);
  const simd::Vec3Lanes along{dir.x - n_dir * n[0], dir.y - n_dir * n[1], dir.z - n_dir * n[2]};
  const Double4 major_u = M(0, 0) * along.x + M(0, 1) * along.y + M(0, 2) * along.z;
  const Double4 major_v = M(1, 0) * along.x + M(1, 1) * along.y + M(1, 2) * along.z;
  MaterialTextures::FootprintLanes footprint;
  footprint.minor_m = range * footprint_per_range_;
  const Double4 cos_incidence = lanes([&](int k) { return std::max(std::abs(n_dir[k]), config_.min_incidence_cos); });
  footprint.major_m = footprint.minor_m / cos_incidence;
  footprint.major_u = major_u;
  footprint.major_v = major_v;
  const Double4 axis_sq = major_u * major_u + major_v * major_v;
  const bool any_round = axis_sq[0] <= kMinAxisSquaredNorm || axis_sq[1] <= kMinAxisSquaredNorm ||
                         axis_sq[2] <= kMinAxisSquaredNorm || axis_sq[3] <= kMinAxisSquaredNorm;
  if (any_round) {  // SurfaceFootprint::round(minor) where the view has no direction on the surface
    const auto round = [&](int k) { return axis_sq[k] <= kMinAxisSquaredNorm; };
    footprint.major_m = lanes([&](int k) { return round(k) ? footprint.minor_m[k] : footprint.major_m[k]; });
    footprint.major_u = lanes([&](int k) { return round(k) ? 0.0 : major_u[k]; });
    footprint.major_v = lanes([&](int k) { return round(k) ? 0.0 : major_v[k]; });
  }
  MaterialTextures::Lanes<CoarseAlbedo> coarse;
  if (texture.split.any()) {
    for (int k = 0; k < kLanes; ++k) {
      coarse[static_cast<std::size_t>(k)] =
          CoarseAlbedo::bilinear(texture.corners[0], texture.corners[1], texture.corners[2], texture.corners[3],
                                 static_cast<float>(pixel_x(k) - block_x0) * per_col, ty);
    }
  }
  const Double4 albedo = textures_.albedo_lanes(plane.material, u, v, footprint, texture.split, coarse);
  shader_.seen_on_plane(albedo, textures_.material(plane.material).specular, point, plane.normal, dir, range,
                        count, out);
}

TraceStats RadianceTracer::trace_rows(int row_begin, int row_end, TraceScratch& scratch,
                                      float* radiance) const {
  TraceStats stats;
  const int block = config_.cast_block_px;
  const int width = camera_.width_px, last_x = width - 1, last_y = camera_.height_px - 1;
  const int blocks_x = (width + block - 1) / block;
  int top_row_cast = -1;  // the corner row currently in scratch.top
  for (int by = row_begin; by < row_end; by += block) {
    const int y_top = by, y_bottom = std::min(by + block, last_y);
    const int rows = std::min(block, row_end - by);
    if (top_row_cast != y_top) stats.world_casts += cast_corner_row(y_top, scratch.top);
    stats.world_casts += cast_corner_row(y_bottom, scratch.bottom);
    for (int bx = 0; bx < blocks_x; ++bx) {
      const int x0 = bx * block, x_right = std::min(x0 + block, last_x);
      const int cols = std::min(block, width - x0);
      const auto i = static_cast<std::size_t>(bx);
      const TraceScratch::Corner &c00 = scratch.top[i], &c10 = scratch.top[i + 1];
      const TraceScratch::Corner &c01 = scratch.bottom[i], &c11 = scratch.bottom[i + 1];
      const bool distinct_corners = x_right > x0 && y_bottom > y_top;
      Plane plane;
      if (distinct_corners && !c00.hit && !c10.hit && !c01.hit && !c11.hit) {
        ++stats.sky_blocks;
        for (int y = by; y < by + rows; ++y) {
          float* out = radiance + static_cast<std::size_t>(y) * width;
          for (int x = x0; x < x0 + cols; ++x) {
            out[x] = static_cast<float>(shader_.sky(ray_D(x, y).normalized()));
          }
        }
      } else if (distinct_corners && c00.hit && c10.hit && c01.hit && c11.hit &&
                 fit_plane(c00, c10, c01, c11, plane)) {
        ++stats.planar_blocks;
        const BlockTexture texture = block_texture(c00, c10, c01, c11);
        stats.interpolated_texture_blocks += texture.split.any();
        const float per_col = 1.f / static_cast<float>(x_right - x0);
        const float per_row = 1.f / static_cast<float>(y_bottom - y_top);
        for (int y = by; y < by + rows; ++y) {
          float* out = radiance + static_cast<std::size_t>(y) * width;
          const float ty = static_cast<float>(y - y_top) * per_row;
          for (int x = x0; x < x0 + cols; x += MaterialTextures::kLanes) {
            shade_planar_lanes(plane, texture, x, std::min(MaterialTextures::kLanes, x0 + cols - x), y,
                               x0, per_col, ty, out + x);
          }
        }
      } else {
        ++stats.cast_blocks;
        for (int y = by; y < by + rows; ++y) {
          float* out = radiance + static_cast<std::size_t>(y) * width;
          for (int x = x0; x < x0 + cols; ++x) out[x] = static_cast<float>(shade_pixel(x, y, stats));
        }
      }
    }
    std::swap(scratch.top, scratch.bottom);
    top_row_cast = y_bottom;
  }
  return stats;
}

}  // namespace deckloc::sim
