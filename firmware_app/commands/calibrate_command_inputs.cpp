#include "firmware_app/commands/calibrate_command_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "sim_hal/replay/kitti_scan_io.hpp"
#include "sim_hal/replay/kitti_sequence.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::app {
namespace {

constexpr std::size_t kBytesPerKittiPoint = 16;  // float32 x, y, z, intensity
// An image further than this from its scan's time is named in a notice: at taxi speed the
// points then no longer sit where the image saw them.
constexpr double kFarImageOffsetS = 0.05;

std::size_t nearest_index(const std::vector<TimeNs>& times, TimeNs t) {
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  if (it == times.begin()) return 0;
  if (it == times.end()) return times.size() - 1;
  const auto before = it - 1;
  return (t - *before) <= (*it - t) ? static_cast<std::size_t>(before - times.begin())
                                    : static_cast<std::size_t>(it - times.begin());
}

std::vector<est::calib::IntensityPoint> read_points(const std::string& path) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error(path + ": cannot read (" + ec.message() + ")");
  hal::LidarScan scan;
  scan.reserve(static_cast<std::size_t>(bytes / kBytesPerKittiPoint) + 1);
  std::string error;
  if (!sim::read_kitti_scan(path, sim::SweepModel{}, scan, error)) throw std::runtime_error(error);
  std::vector<est::calib::IntensityPoint> points;
  points.reserve(scan.size());
  for (const hal::LidarPoint& p : scan) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.intensity)) continue;
    points.push_back({Eigen::Vector3d(p.x, p.y, p.z), p.intensity});
  }
  return points;
}

}  // namespace

CalibrationInputs read_calibration_inputs(const std::string& sequence_dir, int max_frames,
                                          const est::Isometry3& fallback_T_camera_lidar) {
  sim::KittiSequenceOptions options;
  options.sequence_dir = sequence_dir;
  options.want_imu = false;
  const sim::KittiSequence seq = sim::open_kitti_sequence(options);
  if (!seq.left_camera || seq.left_camera->files.empty()) {
    throw std::runtime_error(sequence_dir + ": no images in image_0/ (calibration needs the left camera)");
  }
  if (!seq.lidar || seq.lidar->files.empty()) {
    throw std::runtime_error(sequence_dir + ": no scans in velodyne/ (calibration needs the lidar)");
  }
  CalibrationInputs in;
  in.notices = seq.notices;
  const hal::CameraInfo K = seq.calibration.camera_info();
  in.intrinsics = {K.fx, K.fy, K.cx, K.cy};
  if (const auto T = seq.calibration.T_camera_lidar()) {
    in.initial_T_camera_lidar = sim::isometry_from_pose(*T);
    in.initial_guess_source = "calib.txt Tr";
  } else {
    in.initial_T_camera_lidar = fallback_T_camera_lidar;
    in.initial_guess_source = "the config's sensor mounts (calib.txt has no Tr)";
    in.notices.push_back("calib.txt has no Tr: starting from the config's T_body_camera and T_body_lidar");
  }

  const sim::KittiStream& lidar = *seq.lidar;
  const sim::KittiStream& camera = *seq.left_camera;
  const std::size_t n = lidar.files.size();
  const std::size_t k = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, max_frames)));
  for (std::size_t i = 0; i < k; ++i) {
    // Evenly spread, the first and the last scan included when k > 1.
    const std::size_t scan = k == 1 ? 0 : static_cast<std::size_t>(std::llround(static_cast<double>(i) * (n - 1) / (k - 1)));
    const std::size_t image = nearest_index(camera.times, lidar.times[scan]);
    CalibrationFrameSource src{lidar.files[scan], camera.files[image], lidar.times[scan],
                               to_seconds(camera.times[image] - lidar.times[scan])};
    est::calib::CalibrationFrame frame;
    frame.gray = cv::imread(src.image_file, cv::IMREAD_GRAYSCALE);
    if (frame.gray.empty()) throw std::runtime_error(src.image_file + ": cannot read or decode the image");
    frame.points = read_points(src.scan_file);
    if (std::abs(src.image_offset_s) > kFarImageOffsetS) {
      in.notices.push_back(src.scan_file + ": nearest image " + src.image_file + " is " +
                           std::to_string(src.image_offset_s) + " s away");
    }
    in.frames.push_back(std::move(frame));
    in.sources.push_back(src);
  }
  return in;
}

}  // namespace deckloc::app
