#pragma once
// Radiance of one camera's pixels, one ray through each pixel centre into a DeckWorld.
//
// Casting every pixel into the world (Embree) costs most of the frame time. Most of a deck image
// is large planes (deck, sea, crate faces), so the tracer casts only the corners of
// cast_block_px-square blocks. Where the four corners hit the same material of the same object on
// one plane with one affine uv map (checked on the fourth corner), the block's inner pixels are
// intersected analytically with that plane - exactly what a cast would return for them. Where
// all four see sky the block is sky; any other block (edges, curved meshes) is cast per pixel.
// The approximation: a thing smaller than a block that falls wholly between four corners that
// agree is missed (4 px = 15 cm at 100 m). cast_block_px = 1 casts every pixel.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "sim_hal/sensors/material_textures.hpp"
#include "sim_hal/sensors/stereo_camera_model.hpp"
#include "sim_hal/sensors/surface_shader.hpp"
#include "sim_hal/world/deck_world.hpp"

namespace deckloc::sim {

struct RadianceTracerConfig {
  int cast_block_px = 4;             // >= 1; 1 = every pixel cast into the world
  double max_range_m = 5000.0;       // rays reaching no surface nearer see the sky
  // At grazing incidence a pixel's footprint grows without bound; |cos| is held at this floor
  // (the texture has faded to its mean long before).
  double min_incidence_cos = 0.02;
  // Width of the texture filter in pixels: 1 averages over the pixel's footprint. 0 point-samples
  // the texture, which aliases far away (kept to show in tests what the filter prevents).
  double texture_filter_px = 1.0;
  double coplanar_tolerance_m = 0.002;  // corners this close to one plane share it
  double uv_tolerance_m = 0.002;        // fourth corner's uv vs the affine map of the other three
  // Texture octaves and wear layers whose cells are at least this many block extents (the block's
  // size on the surface) are evaluated at a planar block's corners and interpolated, instead of
  // at every pixel. The interpolation error of such a smooth layer is ~1e-2 of its amplitude
  // (far under one gray level); 0 evaluates everything per pixel.
  double coarse_cells_per_block = 8.0;
};

struct TraceStats {
  std::uint64_t world_casts = 0;
  std::uint64_t planar_blocks = 0;  // filled analytically
  std::uint64_t sky_blocks = 0;
  std::uint64_t cast_blocks = 0;    // cast per pixel
  std::uint64_t interpolated_texture_blocks = 0;  // planar blocks with a coarse texture part
  void add(const TraceStats& o);
};

// Per-thread working memory, sized once for an image width.
struct TraceScratch {
  struct Corner {
    bool hit = false;
    RayHit surface;
  };
  std::vector<Corner> top, bottom;  // the corner rows above and below the current block row
  void reserve(int image_width, int block_px);
};

class RadianceTracer {
 public:
  RadianceTracer(const DeckWorld& world, const SeaSurface& sea, const StereoCameraModel& camera,
                 const Eigen::Isometry3d& T_D_camera, const MaterialTextures& textures,
                 const SurfaceShader& shader, const RadianceTracerConfig& config);

  // Radiance of image rows [row_begin, row_end) into `radiance` (width x height floats, row
  // major). row_begin must be a multiple of cast_block_px.
  TraceStats trace_rows(int row_begin, int row_end, TraceScratch& scratch, float* radiance) const;

 private:
  struct Plane;
  struct BlockTexture {
    AlbedoSplit split;
    std::array<CoarseAlbedo, 4> corners;  // c00, c10, c01, c11
  };
  BlockTexture block_texture(const TraceScratch::Corner& c00, const TraceScratch::Corner& c10,
                             const TraceScratch::Corner& c01, const TraceScratch::Corner& c11) const;
  Eigen::Vector3d ray_D(double x, double y) const;  // unnormalised, through pixel (x, y)
  bool cast(const Eigen::Vector3d& ray, RayHit& hit) const;
  int cast_corner_row(int y, std::vector<TraceScratch::Corner>& corners) const;
  double shade_hit(const RayHit& hit, const Eigen::Vector3d& ray) const;
  // uv_from_point: the surface's affine map from a point to uv where known (planar blocks), so
  // the footprint's orientation in uv is known too; null gives a round footprint.
  double shade_hit(const RayHit& hit, const Eigen::Vector3d& ray, const Eigen::Matrix<double, 2, 3>* uv_from_point,
                   const AlbedoSplit& split, const CoarseAlbedo& coarse) const;
  double footprint_m(const RayHit& hit, const Eigen::Vector3d& unit_ray) const;
  SurfaceFootprint oriented_footprint(const RayHit& hit, const Eigen::Vector3d& unit_ray,
                                      const Eigen::Matrix<double, 2, 3>& uv_from_point) const;
  double shade_pixel(int x, int y, TraceStats& stats) const;
  void shade_planar_lanes(const Plane& plane, const BlockTexture& texture, int x, int count, int y,
                          int block_x0, float per_col, float ty, float* out) const;
  bool fit_plane(const TraceScratch::Corner& c00, const TraceScratch::Corner& c10,
                 const TraceScratch::Corner& c01, const TraceScratch::Corner& c11,
                 Plane& plane) const;

  const DeckWorld& world_;
  const SeaSurface& sea_;
  const StereoCameraModel& camera_;
  const MaterialTextures& textures_;
  const SurfaceShader& shader_;
  RadianceTracerConfig config_;
  Eigen::Vector3d origin_D_;
  Eigen::Vector3d ray_at_origin_px_;  // ray through pixel (0, 0)
  Eigen::Vector3d ray_step_x_, ray_step_y_;  // change of the ray per pixel
  double footprint_per_range_;  // texture_filter_px / f: footprint at normal incidence per metre
};

}  // namespace deckloc::sim
