#pragma once
// Analytic scenes (a floor and axis-aligned boxes, optionally walls) and a spinning-lidar caster
// for the lidar odometry tests: the same sweep convention as the simulator (clockwise from
// azimuth +180 degrees, column c at (c + 0.5) / columns of the sweep, each point in the lidar frame
// at its own capture time), with exactly known geometry.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/lidar_odometry/lidar_point.hpp"

namespace deckloc::test {

struct Box {
  Eigen::Vector3d lo, hi;
};

struct Scene {
  bool floor = true;               // z = 0
  std::vector<Box> boxes;
  std::vector<double> walls_y;     // infinite walls y = const (a corridor)
  // Distance from p to the nearest surface.
  double distance(const Eigen::Vector3d& p) const {
    double d = floor ? std::abs(p.z()) : std::numeric_limits<double>::infinity();
    for (double y : walls_y) d = std::min(d, std::abs(p.y() - y));
    for (const Box& b : boxes) {
      const Eigen::Vector3d c = p.cwiseMax(b.lo).cwiseMin(b.hi);
      if ((c - p).norm() > 0) {
        d = std::min(d, (c - p).norm());
      } else {  // inside: distance to the nearest face
        const Eigen::Vector3d a = (p - b.lo).cwiseMin(b.hi - p);
        d = std::min(d, a.minCoeff());
      }
    }
    return d;
  }
  // Distance from p to the nearest of the 12 edges of any box.
  double distance_to_box_edge(const Eigen::Vector3d& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (const Box& b : boxes) {
      for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (double cu : {b.lo[u], b.hi[u]}) {
          for (double cv : {b.lo[v], b.hi[v]}) {
            Eigen::Vector3d q;
            q[axis] = std::clamp(p[axis], b.lo[axis], b.hi[axis]);
            q[u] = cu;
            q[v] = cv;
            d = std::min(d, (p - q).norm());
          }
        }
      }
    }
    return d;
  }
  // Distance from p to the nearest vertical box edge (a line x = const, y = const).
  double distance_to_vertical_edge(const Eigen::Vector3d& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (const Box& b : boxes) {
      for (double x : {b.lo.x(), b.hi.x()}) {
        for (double y : {b.lo.y(), b.hi.y()}) d = std::min(d, std::hypot(p.x() - x, p.y() - y));
      }
    }
    return d;
  }
  bool cast(const Eigen::Vector3d& o, const Eigen::Vector3d& dir, double max_range, double& range) const {
    range = max_range;
    bool hit = false;
    const auto take = [&](double t) {
      if (t > 1e-6 && t < range) {
        range = t;
        hit = true;
      }
    };
    if (floor && dir.z() < 0) take(-o.z() / dir.z());
    for (double y : walls_y) {
      if (std::abs(dir.y()) > 1e-12) take((y - o.y()) / dir.y());
    }
    for (const Box& b : boxes) {
      double t0 = 0, t1 = max_range;
      bool miss = false;
      for (int a = 0; a < 3 && !miss; ++a) {
        if (std::abs(dir[a]) < 1e-12) {
          miss = o[a] < b.lo[a] || o[a] > b.hi[a];
          continue;
        }
        double ta = (b.lo[a] - o[a]) / dir[a], tb = (b.hi[a] - o[a]) / dir[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        miss = t0 > t1;
      }
      if (!miss) take(t0);
    }
    return hit;
  }
};

// A busy yard: boxes of several sizes all around, so every direction is constrained.
inline Scene rich_scene() {
  Scene s;
  const double kBoxes[][6] = {
      {8, -3, 0, 10, 1, 3},   {-12, 4, 0, -9, 8, 2.5}, {3, 9, 0, 6, 11, 4},   {-5, -14, 0, -1, -11, 3},
      {15, 6, 0, 17, 9, 2},   {-20, -6, 0, -17, -2, 5}, {0, -25, 0, 6, -22, 3}, {22, -12, 0, 25, -8, 4},
      {-8, 18, 0, -4, 21, 3}, {12, 20, 0, 14, 24, 2.5}};
  for (const auto& b : kBoxes) s.boxes.push_back({{b[0], b[1], b[2]}, {b[3], b[4], b[5]}});
  return s;
}

struct LidarModel {
  int beams = 32;
  double min_elevation_deg = -14, max_elevation_deg = 18;
  int columns = 360;
  double sweep_s = 0.1;
  double max_range_m = 130;
  double range_noise_m = 0;
  bool ring_known = true;
};

using PoseAt = std::function<Eigen::Isometry3d(double t_s)>;  // T_world_lidar at absolute time

inline est::lo::LidarSweep cast_sweep(const Scene& scene, const LidarModel& m, double start_s, const PoseAt& pose_at,
                                      unsigned seed = 1) {
  constexpr double kPi = 3.14159265358979323846;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, m.range_noise_m > 0 ? m.range_noise_m : 1.0);
  est::lo::LidarSweep sweep;
  sweep.stamp_s = start_s;
  sweep.duration_s = m.sweep_s;
  for (int c = 0; c < m.columns; ++c) {
    const double offset = (c + 0.5) / m.columns * m.sweep_s;
    const Eigen::Isometry3d T = pose_at(start_s + offset);
    const double az = kPi - 2 * kPi * (c + 0.5) / m.columns;
    for (int r = 0; r < m.beams; ++r) {
      const double el = (m.min_elevation_deg + (m.max_elevation_deg - m.min_elevation_deg) * r / (m.beams - 1)) * kPi / 180;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      double range = 0;
      if (!scene.cast(T.translation(), T.linear() * d, m.max_range_m, range)) continue;
      if (m.range_noise_m > 0) range += noise(rng);
      est::lo::LidarPoint p;
      p.x = static_cast<float>(range * d.x());
      p.y = static_cast<float>(range * d.y());
      p.z = static_cast<float>(range * d.z());
      p.intensity = 0.5f;
      p.time_offset_s = static_cast<float>(offset);
      p.ring = m.ring_known ? static_cast<std::uint16_t>(r) : est::lo::kUnknownRing;
      sweep.points.push_back(p);
    }
  }
  return sweep;
}

inline Eigen::Isometry3d pose_xyz_yaw(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

inline PoseAt static_pose(const Eigen::Isometry3d& T) {
  return [T](double) { return T; };
}

// Constant velocity from T0 at t0: v m/s along the world x, yaw rate w rad/s.
inline PoseAt moving_pose(const Eigen::Isometry3d& T0, double t0, const Eigen::Vector3d& v, double w) {
  return [=](double t) {
    Eigen::Isometry3d T = T0;
    T.translation() += v * (t - t0);
    T.linear() = Eigen::AngleAxisd(w * (t - t0), Eigen::Vector3d::UnitZ()).toRotationMatrix() * T0.linear();
    return T;
  };
}

inline double rotation_deg(const Eigen::Isometry3d& T) {
  return Eigen::AngleAxisd(T.linear()).angle() * 180.0 / 3.14159265358979323846;
}

}  // namespace deckloc::test
