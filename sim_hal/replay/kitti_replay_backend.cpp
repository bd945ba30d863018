#include "sim_hal/replay/kitti_replay_backend.hpp"

#include <cmath>
#include <stdexcept>

#include "sim_hal/replay/kitti_image_io.hpp"

namespace deckloc::sim {

namespace {

void validate(const KittiReplayOptions& options) {
  if (!(options.lidar_sweep_duration_s > 0.0) || !std::isfinite(options.lidar_sweep_duration_s)) {
    throw std::runtime_error("KITTI replay: lidar_sweep_duration_s must be > 0, got " +
                             std::to_string(options.lidar_sweep_duration_s));
  }
  if (!(options.lidar_min_range_m >= 0.0) ||
      !(options.lidar_max_range_m > options.lidar_min_range_m)) {
    throw std::runtime_error("KITTI replay: need 0 <= lidar_min_range_m < lidar_max_range_m");
  }
  if (!options.use_camera && !options.use_lidar) {
    throw std::runtime_error("KITTI replay: use_camera and use_lidar are both off");
  }
}

// Mean rate over the whole stream; a stream of one sample has no rate of its own.
double mean_rate_hz(const std::vector<TimeNs>& times, double fallback_hz) {
  if (times.size() < 2) return fallback_hz;
  return static_cast<double>(times.size() - 1) / to_seconds(times.back() - times.front());
}

}  // namespace

std::unique_ptr<KittiReplayBackend> KittiReplayBackend::open(const KittiReplayOptions& options) {
  validate(options);
  KittiSequenceOptions sequence_options;
  sequence_options.sequence_dir = options.sequence_dir;
  sequence_options.ground_truth_file = options.ground_truth_file;
  sequence_options.want_camera = options.use_camera;
  sequence_options.want_lidar = options.use_lidar;
  sequence_options.want_imu = options.use_imu;
  KittiSequence seq = open_kitti_sequence(sequence_options);

  std::unique_ptr<KittiReplayBackend> backend(new KittiReplayBackend());
  backend->rig_.T_camera_lidar = seq.calibration.T_camera_lidar();
  backend->set_up_camera(seq);
  backend->set_up_lidar(seq, options);
  backend->set_up_ground_truth(seq, options.T_body_camera);
  if (seq.imu) backend->imu_ = std::make_unique<KittiImu>(std::move(*seq.imu));
  backend->notices_ = std::move(seq.notices);
  return backend;
}

void KittiReplayBackend::set_up_camera(KittiSequence& seq) {
  if (!seq.left_camera) return;
  hal::CameraInfo info = seq.calibration.camera_info();
  if (seq.left_camera->files.empty()) {
    throw std::runtime_error(seq.left_camera->folder + ": holds no images");
  }
  // calib.txt has no image size; the first image decides it (KITTI sizes differ by sequence).
  const ImageSize size = read_image_size(seq.left_camera->files.front());
  info.width = size.width;
  info.height = size.height;
  if (!seq.right_camera) {
    info.has_right = false;
    info.baseline_m = 0.0;
  }
  rig_.camera = info;
  camera_ = std::make_unique<KittiStereoCamera>(std::move(*seq.left_camera),
                                                std::move(seq.right_camera), info);
}

void KittiReplayBackend::set_up_lidar(KittiSequence& seq, const KittiReplayOptions& options) {
  if (!seq.lidar) return;
  hal::LidarInfo info;
  // KITTI scans carry no ring (consumers recover rings from elevation); a recording's do.
  info.beams = seq.lidar_ring_time_folder.empty() ? 0 : options.lidar_beams;
  info.rate_hz = mean_rate_hz(seq.lidar->times, 1.0 / options.lidar_sweep_duration_s);
  info.min_range_m = options.lidar_min_range_m;
  info.max_range_m = options.lidar_max_range_m;
  rig_.lidar = info;
  SweepModel sweep;
  sweep.sweep_duration_s = options.lidar_sweep_duration_s;
  sweep.direction = options.lidar_spin;
  lidar_ = std::make_unique<KittiLidar>(std::move(*seq.lidar), info, sweep, seq.lidar_ring_time_folder);
}

void KittiReplayBackend::set_up_ground_truth(const KittiSequence& seq,
                                             const hal::Pose3& T_body_camera) {
  if (seq.deck_ground_truth) {
    rig_.has_ground_truth = true;
    ground_truth_ = std::make_unique<KittiGroundTruth>(*seq.deck_ground_truth);
    return;
  }
  if (!seq.ground_truth) return;
  rig_.has_ground_truth = true;
  ground_truth_ =
      std::make_unique<KittiGroundTruth>(deck_poses_from_kitti(*seq.ground_truth, T_body_camera));
}

}  // namespace deckloc::sim
