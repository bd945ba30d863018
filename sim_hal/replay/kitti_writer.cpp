#include "sim_hal/replay/kitti_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "sim_hal/replay/kitti_layout.hpp"
#include "sim_hal/replay/kitti_image_io.hpp"
#include "sim_hal/replay/kitti_imu_io.hpp"
#include "sim_hal/replay/kitti_scan_io.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::sim {

namespace fs = std::filesystem;

namespace {

using namespace kitti_layout;


void create_folder(const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec)
    throw std::runtime_error(folder.string() + ": cannot create folder (" + ec.message() + ")");
}

void write_text_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path.string() + ": cannot create file");
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

std::string frame_name(std::size_t index, const char* extension) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu%s", index, extension);
  return name;
}

// Seconds with 9 decimals: the nanosecond stamp survives the round trip through text.
std::string format_seconds(TimeNs t) {
  char text[48];
  std::snprintf(text, sizeof text, "%.9f", to_seconds(t));
  return text;
}

// Enough digits that a pose read back differs by less than 1e-9 relative.
std::string format_number(double v) {
  if (v == 0.0) v = 0.0;  // print -0 as 0
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

std::string format_times(const std::vector<TimeNs>& times) {
  std::string text;
  for (const TimeNs t : times) text += format_seconds(t) + "\n";
  return text;
}

std::string format_matrix_line(const KittiMatrix3x4& m) {
  std::string line;
  for (std::size_t i = 0; i < m.size(); ++i) line += (i ? " " : "") + format_number(m[i]);
  return line;
}

KittiMatrix3x4 projection_matrix(const hal::CameraInfo& camera, double tx_m) {
  // P = K [I | t]: the right camera of a rectified pair sits at x = +baseline, so t = -baseline.
  return {camera.fx, 0.0, camera.cx, camera.fx * tx_m, 0.0, camera.fy, camera.cy, 0.0, 0.0,
          0.0,       1.0, 0.0};
}

std::string calibration_text(const hal::RigDescription& rig) {
  const hal::CameraInfo& camera = *rig.camera;
  std::string text = "P0: " + format_matrix_line(projection_matrix(camera, 0.0)) + "\n";
  if (camera.has_right) {
    text += "P1: " + format_matrix_line(projection_matrix(camera, -camera.baseline_m)) + "\n";
  }
  if (rig.T_camera_lidar) {
    text +=
        "Tr: " + format_matrix_line(kitti_from_isometry(isometry_from_pose(*rig.T_camera_lidar))) +
        "\n";
  }
  return text;
}

// T_deck_body at time t, interpolated between the bracketing samples (slerp for the rotation).
Eigen::Isometry3d interpolate_pose(const std::vector<hal::PoseStamped>& poses, TimeNs t,
                                   const std::string& file_for_errors) {
  if (poses.empty() || t < poses.front().stamp || t > poses.back().stamp) {
    throw std::runtime_error(file_for_errors + ": ground truth does not cover image time " +
                             format_seconds(t) + " s");
  }
  const auto after =
      std::lower_bound(poses.begin(), poses.end(), t,
                       [](const hal::PoseStamped& p, TimeNs time) { return p.stamp < time; });
  if (after->stamp == t) return isometry_from_pose(after->pose);
  const hal::PoseStamped& a = *(after - 1);
  const hal::PoseStamped& b = *after;
  const double alpha = static_cast<double>(t - a.stamp) / static_cast<double>(b.stamp - a.stamp);
  const Eigen::Isometry3d Ta = isometry_from_pose(a.pose);
  const Eigen::Isometry3d Tb = isometry_from_pose(b.pose);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(Ta.linear())
                   .slerp(alpha, Eigen::Quaterniond(Tb.linear()))
                   .toRotationMatrix();
  T.translation() = (1.0 - alpha) * Ta.translation() + alpha * Tb.translation();
  return T;
}

// 17 significant digits: a replay reads back exactly the ground truth that was recorded.
std::string format_exact(double v) {
  if (v == 0.0) v = 0.0;  // print -0 as 0
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string tum_line(const hal::PoseStamped& p) {
  const auto& t = p.pose.translation;
  const auto& q = p.pose.quaternion_xyzw;
  std::string line = format_seconds(p.stamp);
  for (const double v : {t[0], t[1], t[2], q[0], q[1], q[2], q[3]}) line += " " + format_exact(v);
  return line + "\n";
}

void require_increasing(const std::vector<TimeNs>& times, TimeNs t, const std::string& what) {
  if (!times.empty() && t <= times.back()) {
    throw std::runtime_error(what + ": stamp " + format_seconds(t) +
                             " s is not after the previous one " + format_seconds(times.back()) +
                             " s");
  }
}

}  // namespace

KittiWriter::KittiWriter(const KittiWriterOptions& options, const hal::RigDescription& rig)
    : options_(options) {
  if (options_.out_dir.empty()) throw std::runtime_error("KITTI writer: out_dir is empty");
  const fs::path calib = fs::path(options_.out_dir) / "calib.txt";
  if (!rig.camera) {
    throw std::runtime_error(calib.string() +
                             ": cannot write without camera intrinsics (KITTI requires P0)");
  }
  create_folder(options_.out_dir);
  write_text_file(calib, calibration_text(rig));
}

std::string KittiWriter::create_sensor_folder(const char* folder) {
  const fs::path path = fs::path(options_.out_dir) / folder;
  create_folder(path);
  return path.string();
}

void KittiWriter::write_stereo_frame(const hal::StereoFrame& frame) {
  const std::size_t index = image_times_.size();
  const bool has_right = !frame.right.empty();
  if (!stereo_) stereo_ = has_right;
  const fs::path left = fs::path(options_.out_dir) / kLeftFolder / frame_name(index, ".png");
  require_increasing(image_times_, frame.stamp, left.string());
  if (has_right != *stereo_) {
    throw std::runtime_error(left.string() + ": frame " + (has_right ? "has" : "lacks") +
                             " a right image unlike the first frame; image_1/ would not match");
  }
  if (index == 0) create_sensor_folder(kLeftFolder);
  if (!has_right) {
    write_gray_png(left.string(), frame.left);
  } else {
    if (index == 0) create_sensor_folder(kRightFolder);
    // The two PNGs are compressed at once: encoding a 1080p image is the recorder's largest serial
    // step (measured: a 60 s nominal recording took 5:40 with them one after the other).
    const std::string right = (fs::path(options_.out_dir) / kRightFolder / frame_name(index, ".png")).string();
    std::exception_ptr right_error;
    std::thread right_writer([&] {
      try {
        write_gray_png(right, frame.right);
      } catch (...) {
        right_error = std::current_exception();
      }
    });
    std::exception_ptr left_error;
    try {
      write_gray_png(left.string(), frame.left);
    } catch (...) {
      left_error = std::current_exception();
    }
    right_writer.join();
    if (left_error) std::rethrow_exception(left_error);
    if (right_error) std::rethrow_exception(right_error);
  }
  image_times_.push_back(frame.stamp);
}

void KittiWriter::write_lidar_scan(const hal::LidarScan& scan) {
  const std::size_t index = lidar_times_.size();
  const fs::path file = fs::path(options_.out_dir) / kLidarFolder / frame_name(index, ".bin");
  const TimeNs mid_sweep = scan.stamp + scan.sweep_duration / 2;
  require_increasing(lidar_times_, mid_sweep, file.string());
  if (index == 0) {
    create_sensor_folder(kLidarFolder);
    create_sensor_folder(kRingTimeFolder);
  }
  write_kitti_scan(file.string(), scan);
  write_ring_time_sidecar(
      (fs::path(options_.out_dir) / kRingTimeFolder / frame_name(index, ".bin")).string(), scan);
  lidar_times_.push_back(mid_sweep);
}

void KittiWriter::write_imu_sample(const hal::ImuSample& sample) {
  const fs::path path = fs::path(options_.out_dir) / kImuFile;
  if (!imu_csv_.is_open()) {
    imu_csv_.open(path);
    if (!imu_csv_) throw std::runtime_error(path.string() + ": cannot create");
    imu_csv_ << kImuCsvHeader << '\n';
  }
  if (last_imu_stamp_ && sample.stamp <= *last_imu_stamp_) {
    throw std::runtime_error(path.string() + ": stamp " + format_seconds(sample.stamp) +
                             " s is not after the previous one");
  }
  last_imu_stamp_ = sample.stamp;
  imu_csv_ << imu_csv_line(sample);
  if (!imu_csv_) throw std::runtime_error(path.string() + ": write failed");
}

void KittiWriter::write_ground_truth(const hal::PoseStamped& T_deck_body) {
  if (!ground_truth_.empty() && T_deck_body.stamp <= ground_truth_.back().stamp) {
    throw std::runtime_error(options_.out_dir + "/groundtruth.tum: stamp " +
                             format_seconds(T_deck_body.stamp) +
                             " s is not after the previous one");
  }
  ground_truth_.push_back(T_deck_body);
}

void KittiWriter::finish() {
  if (finished_) throw std::runtime_error(options_.out_dir + ": KittiWriter::finish called twice");
  finished_ = true;
  if (imu_csv_.is_open()) {
    imu_csv_.close();
    if (!imu_csv_) throw std::runtime_error(options_.out_dir + "/" + kImuFile + ": write failed on close");
  }
  write_timestamps();
  write_ground_truth_files();
}

void KittiWriter::write_timestamps() const {
  const fs::path dir(options_.out_dir);
  const bool has_camera = !image_times_.empty();
  const bool has_lidar = !lidar_times_.empty();
  if (!has_camera && !has_lidar) return;
  // KITTI's times.txt is the camera clock; a lidar-only recording has only the lidar's.
  write_text_file(dir / kTimesName, format_times(has_camera ? image_times_ : lidar_times_));
  if (has_camera && has_lidar && image_times_ != lidar_times_) {
    write_text_file(dir / kLeftFolder / kTimesName, format_times(image_times_));
    write_text_file(dir / kLidarFolder / kTimesName, format_times(lidar_times_));
  }
}

void KittiWriter::write_ground_truth_files() const {
  if (ground_truth_.empty()) return;
  const fs::path dir(options_.out_dir);
  std::string tum;
  for (const hal::PoseStamped& p : ground_truth_) tum += tum_line(p);
  write_text_file(dir / kDeckGroundTruthFile, tum);

  // KITTI poses are those of cam0 relative to the first cam0 frame, at the reference times.
  const std::vector<TimeNs>& times = image_times_.empty() ? lidar_times_ : image_times_;
  if (times.empty()) return;
  const fs::path poses_file = dir / "poses" / (options_.sequence_name + ".txt");
  create_folder(poses_file.parent_path());
  const Eigen::Isometry3d T_body_cam = isometry_from_pose(options_.T_body_camera);
  const Eigen::Isometry3d T_cam0start_deck =
      (interpolate_pose(ground_truth_, times.front(), poses_file.string()) * T_body_cam).inverse();
  std::string text;
  for (const TimeNs t : times) {
    const Eigen::Isometry3d T_deck_cam =
        interpolate_pose(ground_truth_, t, poses_file.string()) * T_body_cam;
    text += format_matrix_line(kitti_from_isometry(T_cam0start_deck * T_deck_cam)) + "\n";
  }
  write_text_file(poses_file, text);
}

}  // namespace deckloc::sim
