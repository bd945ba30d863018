#include "sim_hal/replay/kitti_sequence.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "sim_hal/replay/kitti_imu_io.hpp"
#include "sim_hal/replay/kitti_layout.hpp"
#include "sim_hal/replay/kitti_text.hpp"

namespace deckloc::sim {

namespace fs = std::filesystem;

namespace {

using namespace kitti_layout;


bool folder_exists(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool file_exists(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// A sensor folder's own times.txt wins over the sequence's (sensors at different rates).
fs::path times_file_for(const fs::path& dir, const fs::path& folder) {
  const fs::path own = folder / kTimesName;
  return file_exists(own) ? own : dir / kTimesName;
}

std::size_t count_files_with_extension(const fs::path& folder, const std::string& extension) {
  std::size_t count = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && entry.path().extension() == extension) ++count;
  }
  return count;
}

// KITTI names frame i "%06d" + extension; a hole in the numbering shows up at read time.
std::string frame_file(const fs::path& folder, std::size_t index, const std::string& extension) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu", index);
  return (folder / (name + extension)).string();
}

// Frame i of the folder is "%06d" + extension, captured at times[i]. The folder must hold one
// file per timestamp line: a different count means the times belong to something else.
KittiStream index_stream_with_times(const fs::path& folder, const std::string& extension,
                                    const std::string& times_file, std::vector<TimeNs> times) {
  const std::size_t file_count = count_files_with_extension(folder, extension);
  if (file_count != times.size()) {
    throw std::runtime_error(times_file + ": has " + std::to_string(times.size()) +
                             " timestamp lines but " + folder.string() + " has " +
                             std::to_string(file_count) + " " + extension + " files");
  }
  KittiStream stream;
  stream.folder = folder.string();
  stream.times_file = times_file;
  stream.times = std::move(times);
  stream.files.reserve(file_count);
  for (std::size_t i = 0; i < file_count; ++i) {
    stream.files.push_back(frame_file(folder, i, extension));
  }
  return stream;
}

KittiStream index_stream(const fs::path& dir, const fs::path& folder,
                         const std::string& extension) {
  const std::string times_file = times_file_for(dir, folder).string();
  return index_stream_with_times(folder, extension, times_file, read_timestamps_file(times_file));
}

void index_cameras(const fs::path& dir, KittiSequence& seq) {
  const fs::path left = dir / kLeftFolder;
  const fs::path right = dir / kRightFolder;
  if (!folder_exists(left)) {
    seq.notices.push_back("camera requested but " + left.string() +
                          " does not exist; running without the camera");
    return;
  }
  seq.left_camera = index_stream(dir, left, kImageExtension);
  if (!folder_exists(right)) {
    seq.notices.push_back("no " + right.string() + "; running with the left camera only");
    return;
  }
  if (!seq.calibration.P1) {
    throw std::runtime_error((dir / "calib.txt").string() + ": has no P1 but " + right.string() +
                             " exists; the stereo baseline comes from P1");
  }
  // The right camera is triggered with the left one, so image_0's times apply to both.
  seq.right_camera = index_stream_with_times(right, kImageExtension, seq.left_camera->times_file,
                                             seq.left_camera->times);
}

void index_lidar(const fs::path& dir, KittiSequence& seq) {
  const fs::path folder = dir / kLidarFolder;
  if (!folder_exists(folder)) {
    seq.notices.push_back("lidar requested but " + folder.string() +
                          " does not exist; running without the lidar");
    return;
  }
  seq.lidar = index_stream(dir, folder, kScanExtension);
}

// Returns the ground-truth file to use, or an empty path when there is none.
fs::path find_ground_truth_file(const fs::path& dir, const std::string& explicit_file,
                                std::vector<std::string>& notices) {
  if (!explicit_file.empty()) {
    if (!file_exists(explicit_file)) {
      throw std::runtime_error(explicit_file + ": ground truth file does not exist");
    }
    return explicit_file;
  }
  const fs::path poses_folder = dir / "poses";
  if (folder_exists(poses_folder)) {
    std::vector<fs::path> candidates;
    for (const fs::directory_entry& entry : fs::directory_iterator(poses_folder)) {
      if (entry.is_regular_file() && entry.path().extension() == ".txt") {
        candidates.push_back(entry.path());
      }
    }
    if (candidates.size() == 1) return candidates.front();
    if (candidates.size() > 1) {
      notices.push_back(poses_folder.string() + " holds " + std::to_string(candidates.size()) +
                        " .txt files; ground truth ignored (name one with ground_truth_file)");
      return {};
    }
  }
  // Official tree: dataset/sequences/00 -> dataset/poses/00.txt.
  const fs::path official =
      dir.parent_path().parent_path() / "poses" / (dir.filename().string() + ".txt");
  return file_exists(official) ? official : fs::path();
}

std::optional<KittiGroundTruthPoses> read_ground_truth(const fs::path& dir,
                                                       const std::string& explicit_file,
                                                       KittiSequence& seq) {
  const fs::path file = find_ground_truth_file(dir, explicit_file, seq.notices);
  if (file.empty()) return std::nullopt;
  KittiGroundTruthPoses gt;
  gt.file = file.string();
  gt.T_cam0start_cam0 = read_kitti_poses_file(gt.file);
  // KITTI poses are cam0 poses at the image times, whether or not the camera is replayed.
  const std::string times_file = seq.left_camera ? seq.left_camera->times_file
                                                 : times_file_for(dir, dir / kLeftFolder).string();
  gt.times = seq.left_camera ? seq.left_camera->times : read_timestamps_file(times_file);
  if (gt.times.size() != gt.T_cam0start_cam0.size()) {
    throw std::runtime_error(gt.file + ": has " + std::to_string(gt.T_cam0start_cam0.size()) +
                             " poses but " + times_file + " has " +
                             std::to_string(gt.times.size()) +
                             " image times (one cam0 pose per image)");
  }
  return gt;
}

// "dir/" and "dir" name the same sequence; the trailing slash must not change its name.
fs::path normalised_directory(const std::string& sequence_dir) {
  fs::path dir = fs::absolute(sequence_dir).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();
  return dir;
}

}  // namespace

KittiSequence open_kitti_sequence(const KittiSequenceOptions& options) {
  if (options.sequence_dir.empty()) throw std::runtime_error("KITTI replay: sequence_dir is empty");
  const fs::path dir = normalised_directory(options.sequence_dir);
  if (!folder_exists(dir)) throw std::runtime_error(dir.string() + ": not a directory");
  KittiSequence seq;
  seq.dir = dir.string();
  seq.calibration = read_kitti_calibration((dir / "calib.txt").string());
  if (options.want_camera) index_cameras(dir, seq);
  if (options.want_lidar) index_lidar(dir, seq);
  if (!seq.left_camera && !seq.lidar) {
    throw std::runtime_error(seq.dir + ": no usable sensor (need " + kLeftFolder + "/ or " +
                             kLidarFolder + "/, and the sensor enabled)");
  }
  if (seq.lidar && folder_exists(dir / kRingTimeFolder)) {
    seq.lidar_ring_time_folder = (dir / kRingTimeFolder).string();
  }
  if (options.want_imu && file_exists(dir / kImuFile)) seq.imu = read_imu_csv((dir / kImuFile).string());
  const bool explicit_tum = fs::path(options.ground_truth_file).extension() == ".tum";
  const fs::path native_tum = dir / kDeckGroundTruthFile;
  if (explicit_tum) {
    if (!file_exists(options.ground_truth_file)) {
      throw std::runtime_error(options.ground_truth_file + ": ground truth file does not exist");
    }
    seq.deck_ground_truth = read_tum_poses_file(options.ground_truth_file);
  } else if (options.ground_truth_file.empty() && file_exists(native_tum)) {
    seq.deck_ground_truth = read_tum_poses_file(native_tum.string());
  } else {
    seq.ground_truth = read_ground_truth(dir, options.ground_truth_file, seq);
  }
  return seq;
}

}  // namespace deckloc::sim
