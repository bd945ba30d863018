#include "estimation/lidar_odometry/feature_extraction.hpp"

#include <algorithm>
#include <cmath>

namespace deckloc::est::lo {
namespace {

constexpr double kPi = 3.14159265358979323846;

double angle_between(double a, double b) {
  double d = std::fmod(std::abs(a - b), 2 * kPi);
  return d > kPi ? 2 * kPi - d : d;
}

}  // namespace

FeatureExtractor::FeatureExtractor(const FeatureConfig& config, int max_rings, std::size_t max_points)
    : config_(config), ring_members_(static_cast<std::size_t>(max_rings)) {
  const std::size_t per_ring = max_points / static_cast<std::size_t>(std::max(1, max_rings)) + 1;
  for (auto& r : ring_members_) r.reserve(per_ring);
  ring_.reserve(max_points);
  order_.reserve(max_points);
  steps_.reserve(max_points);
  background_.reserve(2 * static_cast<std::size_t>(std::max(0, config.paint_half_window)));
}

void FeatureExtractor::extract(const std::vector<LidarPoint>& points, FeatureSet& out) {
  out.clear();
  points_ = &points;
  for (auto& r : ring_members_) r.clear();
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const std::uint16_t ring = points[i].ring;
    if (ring < ring_members_.size()) ring_members_[ring].push_back(i);
  }
  for (std::size_t r = 0; r < ring_members_.size(); ++r) {
    if (!ring_members_[r].empty()) extract_ring(static_cast<std::uint16_t>(r), out);
  }
}

void FeatureExtractor::extract_ring(std::uint16_t ring, FeatureSet& out) {
  std::vector<std::uint32_t>& members = ring_members_[ring];
  const auto& pts = *points_;
  // Firing order is time order; replayed scans may list a ring's points in another order.
  const auto earlier = [&](std::uint32_t a, std::uint32_t b) { return pts[a].time_offset_s < pts[b].time_offset_s; };
  if (!std::is_sorted(members.begin(), members.end(), earlier)) std::stable_sort(members.begin(), members.end(), earlier);

  ring_.clear();
  for (const std::uint32_t i : members) {
    RingPoint rp;
    rp.x = Eigen::Vector3d(pts[i].x, pts[i].y, pts[i].z);
    rp.range = rp.x.norm();
    if (rp.range < config_.min_range_m || rp.range > config_.max_range_m) continue;
    rp.azimuth = std::atan2(rp.x.y(), rp.x.x());
    rp.time_offset_s = pts[i].time_offset_s;
    rp.intensity = pts[i].intensity;
    ring_.push_back(rp);
  }
  const std::size_t h = static_cast<std::size_t>(config_.half_window);
  if (ring_.size() < 2 * h + 1) return;

  // The ring's azimuth step: the median step between consecutive returns.
  steps_.clear();
  for (std::size_t i = 1; i < ring_.size(); ++i) steps_.push_back(angle_between(ring_[i].azimuth, ring_[i - 1].azimuth));
  std::nth_element(steps_.begin(), steps_.begin() + static_cast<long>(steps_.size() / 2), steps_.end());
  const double step = std::max(1e-6, steps_[steps_.size() / 2]);

  compute_smoothness(step);
  mark_guards(step);
  if (config_.paint_contrast > 0) mark_paint(step);

  // Sectors of equal point count over the usable part [h, n - h) of the ring.
  const std::size_t first = h, last = ring_.size() - h;
  const std::size_t sectors = static_cast<std::size_t>(std::max(1, config_.sectors));
  for (std::size_t s = 0; s < sectors; ++s) {
    const std::size_t b = first + (last - first) * s / sectors, e = first + (last - first) * (s + 1) / sectors;
    if (e > b) select_in_sector(b, e, ring, out);
  }
  // Paint is not picked per sector: the local map and the scan-to-map source thin it on voxel
  // grids. A paint return may also be a planar feature (the plane fixes height, the line the rest).
  if (config_.paint_contrast > 0) collect_paint(step, ring, out);
}

void FeatureExtractor::compute_smoothness(double step) {
  const std::size_t h = static_cast<std::size_t>(config_.half_window);
  const double max_span = (2.0 * static_cast<double>(h) + config_.max_azimuth_gap_steps) * step;
  for (std::size_t i = 0; i < ring_.size(); ++i) {
    RingPoint& rp = ring_[i];
    if (i < h || i + h >= ring_.size()) {
      rp.excluded = true;
      continue;
    }
    // A window over missing returns mixes distant surfaces: not a local measure.
    if (angle_between(ring_[i - h].azimuth, ring_[i + h].azimuth) > max_span) {
      rp.excluded = true;
      continue;
    }
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();  // eq. 13 numerator
    for (std::size_t j = i - h; j <= i + h; ++j) {
      if (j != i) sum += rp.x - ring_[j].x;
    }
    rp.c = static_cast<float>(sum.norm() / (2.0 * static_cast<double>(h) * rp.range));
  }
}

void FeatureExtractor::mark_guards(double step) {
  const std::size_t h = static_cast<std::size_t>(config_.half_window);
  const double max_gap = config_.max_azimuth_gap_steps * step;
  for (std::size_t i = 0; i + 1 < ring_.size(); ++i) {
    RingPoint& a = ring_[i];
    RingPoint& b = ring_[i + 1];
    if (angle_between(a.azimuth, b.azimuth) > max_gap) continue;
    // Occlusion: the far side of a range jump may be a shadow boundary, not a real edge.
    if (a.range - b.range > config_.occlusion_range_ratio * b.range) {
      for (std::size_t j = (i >= h ? i - h : 0); j <= i; ++j) ring_[j].excluded = true;
    } else if (b.range - a.range > config_.occlusion_range_ratio * a.range) {
      for (std::size_t j = i + 1; j <= std::min(ring_.size() - 1, i + 1 + h); ++j) ring_[j].excluded = true;
    }
  }
  // Near-parallel surfaces: both neighbours much farther than a surface facing the beam gives.
  for (std::size_t i = 1; i + 1 < ring_.size(); ++i) {
    const double facing = config_.parallel_spacing_factor * ring_[i].range * step;
    if ((ring_[i].x - ring_[i - 1].x).norm() > facing && (ring_[i + 1].x - ring_[i].x).norm() > facing) {
      ring_[i].excluded = true;
    }
  }
}

void FeatureExtractor::mark_paint(double step) {
  const std::size_t h = static_cast<std::size_t>(std::max(1, config_.paint_half_window));
  const double max_span = (2.0 * static_cast<double>(h) + config_.max_azimuth_gap_steps) * step;
  for (std::size_t i = h; i + h < ring_.size(); ++i) {
    RingPoint& rp = ring_[i];
    if (rp.excluded || rp.c > config_.paint_max_smoothness) continue;
    if (angle_between(ring_[i - h].azimuth, ring_[i + h].azimuth) > max_span) continue;
    // The background leaves out the point's direct neighbours: a stripe crossed obliquely lights
    // two or three columns.
    background_.clear();
    for (std::size_t j = i - h; j <= i + h; ++j) {
      if (j + 1 < i || j > i + 1) background_.push_back(ring_[j].intensity);
    }
    const auto mid = background_.begin() + static_cast<long>(background_.size() / 2);
    std::nth_element(background_.begin(), mid, background_.end());
    const double background = *mid;
    const double floor = std::max(background, config_.paint_min_step);
    if (rp.intensity >= config_.paint_contrast * floor && rp.intensity - background >= config_.paint_min_step) {
      rp.contrast = static_cast<float>(rp.intensity / floor);
    }
  }
}

void FeatureExtractor::collect_paint(double step, std::uint16_t ring, FeatureSet& out) {
  // A ring crosses a stripe in a run of consecutive bright returns; the run's centroid is one
  // point on the stripe's centre line. Keeping every return instead would let a line fit through
  // the map's paint follow the ring across the stripe rather than the stripe itself.
  const double max_gap = config_.max_azimuth_gap_steps * step;
  for (std::size_t i = 0; i < ring_.size();) {
    if (ring_[i].contrast <= 0) {
      ++i;
      continue;
    }
    std::size_t end = i + 1;
    while (end < ring_.size() && ring_[end].contrast > 0 &&
           angle_between(ring_[end].azimuth, ring_[end - 1].azimuth) <= max_gap) {
      ++end;
    }
    Feature f;
    double time = 0;
    for (std::size_t j = i; j < end; ++j) {
      f.raw += ring_[j].x;
      time += ring_[j].time_offset_s;
      f.contrast = std::max(f.contrast, ring_[j].contrast);
      f.smoothness = std::max(f.smoothness, ring_[j].c);
    }
    const double n = static_cast<double>(end - i);
    f.raw /= n;
    f.p = f.raw;
    f.time_offset_s = static_cast<float>(time / n);
    f.ring = ring;
    out.paint_targets.push_back(f);
    i = end;
  }
}

void FeatureExtractor::select_in_sector(std::size_t begin, std::size_t end, std::uint16_t ring,
                                        FeatureSet& out) {
  order_.clear();
  for (std::size_t i = begin; i < end; ++i) order_.push_back(static_cast<std::uint32_t>(i));
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) { return ring_[a].c > ring_[b].c; });
  const std::size_t h = static_cast<std::size_t>(config_.half_window);
  const auto make = [&](const RingPoint& rp) {
    Feature f;
    f.raw = rp.x;
    f.p = rp.x;
    f.time_offset_s = rp.time_offset_s;
    f.smoothness = rp.c;
    f.ring = ring;
    return f;
  };

  // Picking a feature blocks its window, so features do not bunch on one surface patch.
  const auto block_window = [&](std::size_t i) {
    for (std::size_t j = i - h; j <= i + h; ++j) ring_[j].picked = true;
  };
  int edges = 0;
  for (const std::uint32_t i : order_) {
    RingPoint& rp = ring_[i];
    if (rp.excluded || rp.c <= config_.edge_threshold) continue;
    out.edge_targets.push_back(make(rp));
    if (edges < config_.edges_per_sector && !rp.picked) {
      out.edges.push_back(make(rp));
      block_window(i);
      ++edges;
    }
  }
  int planes = 0;
  for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
    RingPoint& rp = ring_[*it];
    if (rp.excluded || rp.c >= config_.planar_threshold) continue;
    out.plane_targets.push_back(make(rp));
    if (planes < config_.planes_per_sector && !rp.picked) {
      out.planes.push_back(make(rp));
      block_window(*it);
      ++planes;
    }
  }
}

}  // namespace deckloc::est::lo
