#pragma once
// The index of one KITTI odometry sequence directory, read unchanged:
//   calib.txt, times.txt, image_0/NNNNNN.png, image_1/NNNNNN.png, velodyne/NNNNNN.bin,
//   and the ground truth poses/NN.txt when it can be found; and deckloc's additions when present
//   (kitti_layout.hpp): velodyne_ring_time/ (per-point ring and time), imu.csv, and the deck-frame
//   ground truth groundtruth.tum, which is preferred to poses/ (it is at its own full rate).
// Sensors running at different rates carry their own image_0/times.txt or velodyne/times.txt,
// which then overrides the sequence's times.txt for that sensor (image_1 shares image_0's times).
// Everything is validated here, at open, so that replay only has per-frame errors left.
#include <optional>
#include <string>
#include <vector>

#include "hal/time.hpp"
#include "sim_hal/replay/kitti_calib.hpp"

namespace deckloc::sim {

struct KittiSequenceOptions {
  std::string sequence_dir;       // required
  std::string ground_truth_file;  // optional override of the ground-truth search below
  bool want_camera = true;        // index image_0/ (and image_1/) if present
  bool want_lidar = true;         // index velodyne/ if present
  bool want_imu = true;           // read imu.csv if present
};

// One sensor folder: frame i is files[i], captured at times[i].
struct KittiStream {
  std::string folder;
  std::string times_file;  // where the times came from, for messages
  std::vector<std::string> files;
  std::vector<TimeNs> times;
};

// KITTI ground truth: cam0 poses relative to the first cam0 frame, one per image time.
struct KittiGroundTruthPoses {
  std::string file;
  std::vector<KittiMatrix3x4> T_cam0start_cam0;
  std::vector<TimeNs> times;
};

struct KittiSequence {
  std::string dir;
  KittiCalibration calibration;
  std::optional<KittiStream> left_camera;   // image_0/
  std::optional<KittiStream> right_camera;  // image_1/, same times as image_0/
  std::optional<KittiStream> lidar;         // velodyne/
  std::optional<KittiGroundTruthPoses> ground_truth;
  // groundtruth.tum (or a ground_truth_file ending in .tum): T_deck_body as recorded; when set,
  // `ground_truth` is not read.
  std::optional<std::vector<hal::PoseStamped>> deck_ground_truth;
  std::string lidar_ring_time_folder;           // velodyne_ring_time/, or empty
  std::optional<std::vector<hal::ImuSample>> imu;  // imu.csv
  // Things the user should know that are not errors: a requested sensor that is absent, a
  // ground-truth folder that was ambiguous.
  std::vector<std::string> notices;
};

// Indexes and validates the sequence. Throws std::runtime_error with a one-line message naming
// the file (and line, and counts) when the sequence cannot be used: missing or bad calib.txt,
// unreadable or non-increasing timestamps, file counts that differ from the timestamp lines,
// bad or miscounted ground truth, or no usable sensor at all.
//
// Ground truth is looked for, in order: options.ground_truth_file; the only *.txt in
// <dir>/poses/; <dir>/../../poses/<dir name>.txt (the official tree: dataset/sequences/00 and
// dataset/poses/00.txt).
KittiSequence open_kitti_sequence(const KittiSequenceOptions& options);

}  // namespace deckloc::sim
