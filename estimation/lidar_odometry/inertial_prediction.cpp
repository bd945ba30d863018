#include "estimation/lidar_odometry/inertial_prediction.hpp"

#include <algorithm>
#include <cstddef>

namespace deckloc::est::lo {
namespace {

// The sample that applies at t: the last one at or before t (the first when t precedes them all).
std::size_t sample_at(const InertialSamples& s, double t) {
  const auto after = std::upper_bound(s.begin(), s.end(), t,
                                      [](double v, const InertialSample& x) { return v < x.t_s; });
  return after == s.begin() ? 0 : static_cast<std::size_t>(after - s.begin()) - 1;
}

bool covers(const InertialSamples& s, double t0, double t1, double max_gap_s) {
  if (s.empty() || !(t1 >= t0)) return false;
  if (s.front().t_s > t0 + max_gap_s || s.back().t_s < t1 - max_gap_s) return false;
  for (std::size_t i = sample_at(s, t0); i + 1 < s.size() && s[i].t_s < t1; ++i) {
    if (s[i + 1].t_s - s[i].t_s > max_gap_s) return false;
  }
  return true;
}

// Calls piece(start, dt, sample) for each piece of [t0, t1] over which one sample holds, in time
// order.
template <typename Piece>
void for_each_piece(const InertialSamples& s, double t0, double t1, Piece&& piece) {
  double a = t0;
  for (std::size_t i = sample_at(s, t0); a < t1; ++i) {
    const bool last = i + 1 >= s.size();
    const double b = last ? t1 : std::min(t1, s[i + 1].t_s);
    if (b > a) piece(a, b - a, s[i]);
    a = std::max(a, b);
    if (last) break;
  }
}

Eigen::Matrix3d rotation_of(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

}  // namespace

bool body_rotation(const InertialSamples& samples, double t0, double t1, double max_gap_s, Eigen::Matrix3d& R_t0_t1) {
  if (!covers(samples, t0, t1, max_gap_s)) return false;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for_each_piece(samples, t0, t1, [&R](double, double dt, const InertialSample& x) {
    R = R * rotation_of(x.angular_rate_radps * dt);
  });
  R_t0_t1 = R;
  return true;
}

bool velocity_change(const InertialSamples& samples, double t0, double t1, double t_ref,
                     const Eigen::Matrix3d& R_map_body_ref, const Eigen::Vector3d& lever_B,
                     const Eigen::Vector3d& gravity_map, double max_gap_s, Eigen::Vector3d& dv_map) {
  if (!(t_ref >= t0 && t_ref <= t1) || !covers(samples, t0, t1, max_gap_s)) return false;
  Eigen::Matrix3d R_t0_ref;
  body_rotation(samples, t0, t_ref, max_gap_s, R_t0_ref);
  Eigen::Matrix3d R = R_map_body_ref * R_t0_ref.transpose();  // R_map_body(t0)
  const Eigen::Vector3d w0 = samples[sample_at(samples, t0)].angular_rate_radps;
  const Eigen::Vector3d lever_velocity0 = R * w0.cross(lever_B);
  Eigen::Vector3d dv = gravity_map * (t1 - t0);
  for_each_piece(samples, t0, t1, [&R, &dv](double start, double dt, const InertialSample& x) {
    // A sample is the specific force at its own time, so it is turned into the map frame with the
    // attitude of that time (the piece's start, or before it when [t0, t1] starts between two
    // samples): in a 15 degree/s turn the attitude moves 0.15 degrees per 10 ms sample, which at
    // 1 g would be 0.026 m/s^2.
    dv += R * rotation_of(x.angular_rate_radps * (x.t_s - start)) * x.specific_force_mps2 * dt;
    R = R * rotation_of(x.angular_rate_radps * dt);
  });
  const Eigen::Vector3d w1 = samples[sample_at(samples, t1)].angular_rate_radps;
  dv += R * w1.cross(lever_B) - lever_velocity0;
  dv_map = dv;
  return true;
}

}  // namespace deckloc::est::lo
