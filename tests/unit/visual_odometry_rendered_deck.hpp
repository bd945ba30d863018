#pragma once
// Stereo pairs rendered by the deck simulator's analytic FlatDeckWorld (textured non-skid deck,
// painted markers, crates, the moving sea beyond the deck edge) along a gentle curve at 2 m/s,
// with the true camera poses: the input of the visual odometry's end-to-end unit tests.
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "estimation/visual_odometry/stereo_camera.hpp"
#include "sim_hal/sensors/stereo_renderer.hpp"
#include "sim_hal/sensors/test_support/flat_deck_world.hpp"

namespace deckloc::est::vo::test {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRate = 30.0;

inline sim::StereoCameraModel small_camera() {  // the deck camera at 1/3 size (640x360): same field of view
  return sim::StereoCameraModel{}.scaled(1.0 / 3.0);
}

inline StereoIntrinsics intrinsics_of(const sim::StereoCameraModel& c) {
  StereoIntrinsics K;
  K.fx = c.fx();
  K.fy = c.fy();
  K.cx = c.cx_px;
  K.cy = c.cy_px;
  K.baseline_m = c.baseline_m;
  return K;
}

// Optical frame at `position` looking along heading `yaw` (from D's x), pitched down.
inline Eigen::Isometry3d camera_pose(const Eigen::Vector3d& position, double yaw, double pitch_down) {
  const Eigen::Vector3d forward(std::cos(yaw) * std::cos(pitch_down), std::sin(yaw) * std::cos(pitch_down),
                                -std::sin(pitch_down));
  const Eigen::Vector3d right(std::sin(yaw), -std::cos(yaw), 0.0);
  Eigen::Matrix3d R;
  R.col(0) = right;
  R.col(2) = forward;
  R.col(1) = forward.cross(right);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = position;
  return T;
}

inline const sim::testing::FlatDeckWorld& world() {
  static const sim::testing::FlatDeckWorld w = [] {
    sim::testing::FlatDeckWorld deck;
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> x(-20, 40), y(-15, 39.5), s(0.15, 0.6), a(0, kPi);
    for (int i = 0; i < 150; ++i) deck.markers.push_back({{x(rng), y(rng)}, s(rng), a(rng)});
    deck.add_box("crate_a", {14.0, -3.0, 0.0}, {15.5, -1.0, 1.5});
    deck.add_box("crate_b", {20.0, 4.0, 0.0}, {21.0, 6.0, 2.0});
    deck.add_box("crate_c", {18.0, 30.0, 0.0}, {19.0, 31.0, 1.2});
    return deck;
  }();
  return w;
}

struct RenderedSequence {
  std::vector<cv::Mat> left, right;
  std::vector<Eigen::Isometry3d> T_D_c;
};

// One stereo pair at each camera pose (frame k at time k / kRate, for the moving sea).
inline RenderedSequence render_poses(const std::vector<Eigen::Isometry3d>& poses,
                                     const sim::StereoCameraModel& camera = small_camera()) {
  sim::StereoRenderer renderer(camera);
  const std::size_t pixels = static_cast<std::size_t>(camera.width_px) * camera.height_px;
  hal::ImageBuffer l(pixels), r(pixels);
  RenderedSequence seq;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    sim::SeaSurface sea;
    sea.time_s = static_cast<double>(k) / kRate;
    renderer.render(world(), sea, poses[k], sim::SceneLighting{}, 100 + static_cast<std::uint64_t>(k), l, r);
    seq.left.push_back(cv::Mat(camera.height_px, camera.width_px, CV_8UC1, l.data()).clone());
    seq.right.push_back(cv::Mat(camera.height_px, camera.width_px, CV_8UC1, r.data()).clone());
    seq.T_D_c.push_back(poses[k]);
  }
  return seq;
}

// `frames` pairs along a gentle curve at 2 m/s, starting at `start` with heading `yaw0`.
inline RenderedSequence render(const Eigen::Vector3d& start, double yaw0, int frames,
                        const sim::StereoCameraModel& camera = small_camera()) {
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < frames; ++k) {
    const double t = k / kRate;
    const double yaw = yaw0 + 0.05 * t;  // ~3 deg/s turn
    const Eigen::Vector3d p = start + 2.0 * t * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0) +
                              Eigen::Vector3d(0.0, 0.0, 0.01 * std::sin(20.0 * t));  // a little shake
    poses.push_back(camera_pose(p, yaw, 0.12 + 0.003 * std::sin(15.0 * t)));
  }
  return render_poses(poses, camera);
}

// At 2 m/s: `straight` frames straight ahead, then a turn whose yaw rate steps at once from zero
// to `yaw_per_frame` (rad) for `turning` frames and back to zero for `straight` frames more.
inline RenderedSequence render_yaw_rate_steps(const Eigen::Vector3d& start, double yaw0, int straight, int turning,
                                              double yaw_per_frame,
                                              const sim::StereoCameraModel& camera = small_camera()) {
  std::vector<Eigen::Isometry3d> poses;
  Eigen::Vector3d p = start;
  double yaw = yaw0;
  for (int k = 0; k < 2 * straight + turning; ++k) {
    if (k > straight && k <= straight + turning) yaw += yaw_per_frame;
    if (k > 0) p += (2.0 / kRate) * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
    poses.push_back(camera_pose(p, yaw, 0.12));
  }
  return render_poses(poses, camera);
}

inline const RenderedSequence& deck_run() {
  static const RenderedSequence seq = render({0.0, 0.0, 2.5}, 0.0, 12);
  return seq;
}

inline StereoFrameView view(const RenderedSequence& s, int k, double stamp) {
  StereoFrameView v;
  v.left = s.left[static_cast<std::size_t>(k)];
  v.right = s.right[static_cast<std::size_t>(k)];
  v.stamp_s = stamp;
  return v;
}

}  // namespace deckloc::est::vo::test
