#include "estimation/calibration/stamped_pose_interpolation.hpp"

#include <algorithm>

namespace deckloc::est::calib {
namespace {

constexpr double kNsPerS = 1e9;

}  // namespace

std::optional<Isometry3> interpolate_pose(const std::vector<StampedPose>& poses, std::int64_t t_ns,
                                          double max_gap_s) {
  if (poses.empty() || t_ns < poses.front().t_ns || t_ns > poses.back().t_ns) return std::nullopt;
  const auto after = std::lower_bound(poses.begin(), poses.end(), t_ns,
                                      [](const StampedPose& p, std::int64_t t) { return p.t_ns < t; });
  if (after->t_ns == t_ns) return after->T_world_sensor;
  const auto before = after - 1;  // exists: t_ns > front and after->t_ns > t_ns
  const double gap_s = static_cast<double>(after->t_ns - before->t_ns) / kNsPerS;
  if (gap_s > max_gap_s) return std::nullopt;
  const double s = static_cast<double>(t_ns - before->t_ns) / static_cast<double>(after->t_ns - before->t_ns);
  const Eigen::Quaterniond q0(before->T_world_sensor.linear());
  const Eigen::Quaterniond q1(after->T_world_sensor.linear());
  Isometry3 T = Isometry3::Identity();
  T.linear() = q0.slerp(s, q1).toRotationMatrix();
  T.translation() = (1.0 - s) * before->T_world_sensor.translation() + s * after->T_world_sensor.translation();
  return T;
}

std::vector<MotionPair> make_motion_pairs(const std::vector<StampedPose>& camera_poses,
                                          const std::vector<StampedPose>& lidar_poses,
                                          const MotionPairingConfig& config) {
  std::vector<MotionPair> pairs;
  std::optional<StampedPose> start_lidar;
  Isometry3 start_camera = Isometry3::Identity();
  const auto min_span_ns = static_cast<std::int64_t>(config.min_span_s * kNsPerS);
  for (const StampedPose& lidar : lidar_poses) {
    const std::optional<Isometry3> camera = interpolate_pose(camera_poses, lidar.t_ns, config.max_interpolation_gap_s);
    if (!camera) {
      start_lidar.reset();  // a gap: the next pair starts after it
      continue;
    }
    if (!start_lidar) {
      start_lidar = lidar;
      start_camera = *camera;
      continue;
    }
    if (lidar.t_ns - start_lidar->t_ns < min_span_ns) continue;
    MotionPair p;
    p.A_camera = start_camera.inverse() * *camera;
    p.B_lidar = start_lidar->T_world_sensor.inverse() * lidar.T_world_sensor;
    p.t0_ns = start_lidar->t_ns;
    p.t1_ns = lidar.t_ns;
    pairs.push_back(p);
    start_lidar = lidar;
    start_camera = *camera;
  }
  return pairs;
}

}  // namespace deckloc::est::calib
