#include "sim_hal/synthetic/synthetic_sequence.hpp"

#include <stdexcept>

#include "sim_hal/replay/kitti_writer.hpp"
#include "sim_hal/replay/pose_conversions.hpp"
#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
// Random streams drawn from the user seed (the scene uses its own, see synthetic_scene.cpp).
constexpr std::uint64_t kImageNoiseStream = 101;
constexpr std::uint64_t kLidarNoiseStream = 102;

void validate(const SyntheticSequenceOptions& o) {
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("synthetic sequence: ") + what);
  };
  require(o.frame_count >= 1, "frame_count must be >= 1");
  require(o.camera.width >= 1 && o.camera.height >= 1, "image size must be at least 1x1");
  require(o.camera.focal_px > 0.0, "focal_px must be > 0");
  require(o.camera.baseline_m > 0.0, "baseline_m must be > 0");
  require(o.camera.rate_hz > 0.0, "rate_hz must be > 0");
  require(o.lidar.model.beams >= 1, "lidar beams must be >= 1");
  require(o.lidar.model.azimuth_step_deg > 0.0, "lidar azimuth_step_deg must be > 0");
  require(o.lidar.model.sweep_duration_s > 0.0, "lidar sweep_duration_s must be > 0");
  require(o.lidar.model.max_range_m > o.lidar.model.min_range_m, "lidar range limits inverted");
}

// Optical frame (x right, y down, z forward) in a body frame (x forward, y left, z up), tilted
// down by `pitch_down` (a positive rotation about body y lowers the forward axis).
Eigen::Matrix3d camera_rotation_in_body(double pitch_down) {
  Eigen::Matrix3d optical_to_body;
  optical_to_body << 0, 0, 1,  //
      -1, 0, 0,                //
      0, -1, 0;
  return Eigen::AngleAxisd(pitch_down, Eigen::Vector3d::UnitY()).toRotationMatrix() *
         optical_to_body;
}

double path_length_m(const SyntheticSequenceOptions& o) {
  return o.trajectory.speed_mps * o.frame_count / o.camera.rate_hz;
}

}  // namespace

hal::RigDescription SyntheticRig::description(const SpinningLidarModel& lidar,
                                              double rate_hz) const {
  hal::RigDescription rig;
  hal::CameraInfo cam;
  cam.width = camera.width;
  cam.height = camera.height;
  cam.fx = camera.fx;
  cam.fy = camera.fy;
  cam.cx = camera.cx;
  cam.cy = camera.cy;
  cam.baseline_m = baseline_m;
  cam.has_right = true;
  rig.camera = cam;
  hal::LidarInfo lidar_info;
  lidar_info.beams = lidar.beams;
  lidar_info.rate_hz = rate_hz;
  lidar_info.min_range_m = lidar.min_range_m;
  lidar_info.max_range_m = lidar.max_range_m;
  rig.lidar = lidar_info;
  rig.T_camera_lidar = pose_from_isometry(T_camera_lidar());
  rig.has_ground_truth = true;
  return rig;
}

SyntheticRig synthetic_rig(const SyntheticSequenceOptions& options) {
  const SyntheticCameraOptions& c = options.camera;
  SyntheticRig rig;
  rig.camera.width = c.width;
  rig.camera.height = c.height;
  rig.camera.fx = rig.camera.fy = c.focal_px;
  // Principal point at the image centre, in OpenCV's convention (pixel centres at integers).
  rig.camera.cx = 0.5 * c.width;
  rig.camera.cy = 0.5 * c.height;
  rig.baseline_m = c.baseline_m;
  rig.T_body_camera.linear() = camera_rotation_in_body(c.pitch_down_deg * kDegToRad);
  rig.T_body_camera.translation() = Eigen::Vector3d(c.mount_forward_m, 0.0, c.mount_height_m);
  rig.T_body_lidar.translation() =
      Eigen::Vector3d(options.lidar.mount_forward_m, 0.0, options.lidar.mount_height_m);
  return rig;
}

SyntheticScene synthetic_scene(const SyntheticSequenceOptions& options) {
  return SyntheticScene(options.scene, options.seed, SyntheticTrajectory(options.trajectory),
                        path_length_m(options));
}

namespace {

KittiWriter make_writer(const SyntheticSequenceOptions& options, const SyntheticRig& rig,
                        const std::string& out_dir) {
  KittiWriterOptions writer_options;
  writer_options.out_dir = out_dir;
  writer_options.sequence_name = options.sequence_name;
  writer_options.T_body_camera = pose_from_isometry(rig.T_body_camera);
  return KittiWriter(writer_options, rig.description(options.lidar.model, options.camera.rate_hz));
}

// Frame `index` of the stereo pair, seen from the body pose at its stamp.
void render_stereo_frame(const SyntheticSequenceOptions& options, const SyntheticRig& rig,
                         const SyntheticScene& scene, const Eigen::Isometry3d& T_world_body,
                         int index, hal::StereoFrame& frame) {
  const Eigen::Isometry3d T_world_left = T_world_body * rig.T_body_camera;
  const Eigen::Isometry3d T_left_right(Eigen::Translation3d(rig.baseline_m, 0.0, 0.0));
  const std::uint64_t seed = derive_seed(derive_seed(options.seed, kImageNoiseStream), index);
  render_gray_image(scene, rig.camera, T_world_left, options.camera.render, derive_seed(seed, 0),
                    frame.left);
  render_gray_image(scene, rig.camera, T_world_left * T_left_right, options.camera.render,
                    derive_seed(seed, 1), frame.right);
}

// Sweep `index`, centred on the camera frame time as in KITTI.
void cast_scan(const SyntheticSequenceOptions& options, const SyntheticRig& rig,
               const SyntheticScene& scene, const SyntheticTrajectory& trajectory,
               double mid_sweep_s, int index, hal::LidarScan& scan) {
  const SpinningLidarModel& lidar = options.lidar.model;
  SplitMix64 rng(derive_seed(derive_seed(options.seed, kLidarNoiseStream), index));
  cast_lidar_sweep(scene, lidar, trajectory, rig.T_body_lidar,
                   mid_sweep_s - 0.5 * lidar.sweep_duration_s, rng, scan);
  scan.seq = static_cast<std::uint64_t>(index);
}

}  // namespace

void write_synthetic_sequence(const SyntheticSequenceOptions& options, const std::string& out_dir) {
  validate(options);
  const SyntheticRig rig = synthetic_rig(options);
  const SyntheticTrajectory trajectory(options.trajectory);
  const SyntheticScene scene = synthetic_scene(options);
  KittiWriter writer = make_writer(options, rig, out_dir);

  // Buffers allocated once, as the service does.
  const std::size_t pixels = static_cast<std::size_t>(rig.camera.width) * rig.camera.height;
  hal::StereoFrame frame;
  frame.left = hal::ImageBuffer(pixels);
  frame.right = hal::ImageBuffer(pixels);
  hal::LidarScan scan;
  scan.reserve(options.lidar.model.max_points());
  const TimeNs period = from_seconds(1.0 / options.camera.rate_hz);

  for (int i = 0; i < options.frame_count; ++i) {
    const TimeNs stamp = period * i;
    const Eigen::Isometry3d T_world_body = trajectory.T_world_body(to_seconds(stamp));
    frame.stamp = stamp;
    frame.seq = static_cast<std::uint64_t>(i);
    render_stereo_frame(options, rig, scene, T_world_body, i, frame);
    writer.write_stereo_frame(frame);
    cast_scan(options, rig, scene, trajectory, to_seconds(stamp), i, scan);
    writer.write_lidar_scan(scan);
    writer.write_ground_truth({stamp, pose_from_isometry(T_world_body)});
  }
  writer.finish();
}

}  // namespace deckloc::sim
