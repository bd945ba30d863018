// Indexing and open-time validation of a KITTI sequence directory: which files are found, which
// timestamps apply to which sensor, where ground truth comes from, and the messages when a
// sequence cannot be used. Sensor files are empty here: the index does not read them.
#include "sim_hal/replay/kitti_sequence.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "tests/unit/temp_dir.hpp"

namespace deckloc::sim {
namespace {

namespace fs = std::filesystem;

using deckloc::test::TempDir;

void write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

std::string times_text(int count, double period_s) {
  std::string text;
  for (int i = 0; i < count; ++i) text += std::to_string(i * period_s) + "\n";
  return text;
}

std::string identity_poses(int count) {
  std::string text;
  for (int i = 0; i < count; ++i) text += "1 0 0 0 0 1 0 0 0 0 1 " + std::to_string(i) + "\n";
  return text;
}

void touch_frames(const fs::path& folder, int count, const std::string& extension) {
  fs::create_directories(folder);
  for (int i = 0; i < count; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d", i);
    write_file(folder / (name + extension), "");
  }
}

// calib.txt, times.txt and `frames` (empty) files for each sensor asked for.
void make_sequence(const fs::path& dir, int frames, bool left, bool right, bool lidar) {
  write_file(dir / "calib.txt",
             "P0: 500 0 320 0 0 500 240 0 0 0 1 0\nP1: 500 0 320 -60 0 500 240 0 0 0 1 0\n");
  write_file(dir / "times.txt", times_text(frames, 0.1));
  if (left) touch_frames(dir / "image_0", frames, ".png");
  if (right) touch_frames(dir / "image_1", frames, ".png");
  if (lidar) touch_frames(dir / "velodyne", frames, ".bin");
}

KittiSequence open_dir(const fs::path& dir, const std::string& ground_truth_file = "") {
  KittiSequenceOptions options;
  options.sequence_dir = dir.string();
  options.ground_truth_file = ground_truth_file;
  return open_kitti_sequence(options);
}

std::string open_error(const fs::path& dir) {
  try {
    open_dir(dir);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(KittiSequence, IndexesEverySensorWithFramePathsAndTimes) {
  TempDir tmp;
  make_sequence(tmp.path(), 3, true, true, true);
  const KittiSequence seq = open_dir(tmp.path());
  ASSERT_TRUE(seq.left_camera && seq.right_camera && seq.lidar);
  EXPECT_EQ(seq.left_camera->files.at(2), (tmp.path() / "image_0" / "000002.png").string());
  EXPECT_EQ(seq.right_camera->files.at(1), (tmp.path() / "image_1" / "000001.png").string());
  EXPECT_EQ(seq.lidar->files.at(0), (tmp.path() / "velodyne" / "000000.bin").string());
  EXPECT_EQ(seq.left_camera->times, (std::vector<TimeNs>{0, 100'000'000, 200'000'000}));
  EXPECT_EQ(seq.lidar->times, seq.left_camera->times);
  EXPECT_FALSE(seq.ground_truth.has_value());
  EXPECT_TRUE(seq.notices.empty());
}

TEST(KittiSequence, FileCountDifferentFromTimesNamesTimesFileAndBothCounts) {
  TempDir tmp;
  make_sequence(tmp.path(), 3, true, false, false);
  write_file(tmp.path() / "times.txt", times_text(4, 0.1));
  const std::string error = open_error(tmp.path());
  EXPECT_TRUE(contains(error, (tmp.path() / "times.txt").string())) << error;
  EXPECT_TRUE(contains(error, "4 timestamp lines")) << error;
  EXPECT_TRUE(contains(error, "has 3 .png files")) << error;
}

TEST(KittiSequence, NonIncreasingTimestampNamesFileAndLine) {
  TempDir tmp;
  make_sequence(tmp.path(), 3, true, false, false);
  write_file(tmp.path() / "times.txt", "0.0\n0.2\n0.1\n");
  const std::string error = open_error(tmp.path());
  EXPECT_TRUE(contains(error, (tmp.path() / "times.txt").string() + ":3:")) << error;
  EXPECT_TRUE(contains(error, "not after the previous")) << error;
}

TEST(KittiSequence, UnreadableTimestampQuotesFileLineAndText) {
  TempDir tmp;
  make_sequence(tmp.path(), 3, true, false, false);
  write_file(tmp.path() / "times.txt", "0.0\n0.1 s\n0.2\n");
  const std::string error = open_error(tmp.path());
  EXPECT_TRUE(contains(error, "times.txt:2:")) << error;
  EXPECT_TRUE(contains(error, "'0.1 s'")) << error;
  write_file(tmp.path() / "times.txt", "0.0\n\n0.2\n");
  EXPECT_TRUE(contains(open_error(tmp.path()), "times.txt:2: empty line"));
}

TEST(KittiSequence, MissingCalibNamesCalibTxt) {
  TempDir tmp;
  make_sequence(tmp.path(), 2, true, false, true);
  fs::remove(tmp.path() / "calib.txt");
  const std::string error = open_error(tmp.path());
  EXPECT_TRUE(contains(error, (tmp.path() / "calib.txt").string())) << error;
}

TEST(KittiSequence, AbsentRequestedSensorIsANoticeNotAnError) {
  TempDir tmp;
  make_sequence(tmp.path(), 2, false, false, true);
  const KittiSequence seq = open_dir(tmp.path());
  EXPECT_FALSE(seq.left_camera.has_value());
  ASSERT_TRUE(seq.lidar.has_value());
  ASSERT_EQ(seq.notices.size(), 1u);
  EXPECT_TRUE(contains(seq.notices[0], "image_0")) << seq.notices[0];
}

TEST(KittiSequence, SequenceWithoutAnyRequestedSensorIsAnError) {
  TempDir tmp;
  make_sequence(tmp.path(), 2, false, false, true);
  KittiSequenceOptions options;
  options.sequence_dir = tmp.path().string();
  options.want_lidar = false;
  EXPECT_THROW(open_kitti_sequence(options), std::runtime_error);
}

TEST(KittiSequence, SensorTimesFilesOverrideTheSequenceTimes) {
  TempDir tmp;
  make_sequence(tmp.path(), 2, true, true, false);
  touch_frames(tmp.path() / "velodyne", 4, ".bin");
  write_file(tmp.path() / "velodyne" / "times.txt", "0.05\n0.10\n0.15\n0.20\n");
  const KittiSequence seq = open_dir(tmp.path());
  ASSERT_TRUE(seq.lidar && seq.right_camera);
  EXPECT_EQ(seq.lidar->times.size(), 4u);
  EXPECT_EQ(seq.lidar->times_file, (tmp.path() / "velodyne" / "times.txt").string());
  EXPECT_EQ(seq.left_camera->times.size(), 2u);
  EXPECT_EQ(seq.right_camera->times, seq.left_camera->times);
}

TEST(KittiSequence, RightImagesNeedP1) {
  TempDir tmp;
  make_sequence(tmp.path(), 2, true, true, false);
  write_file(tmp.path() / "calib.txt", "P0: 500 0 320 0 0 500 240 0 0 0 1 0\n");
  EXPECT_TRUE(contains(open_error(tmp.path()), "no P1"));
}

TEST(KittiSequence, FindsGroundTruthInPosesFolderOfficialTreeOrOption) {
  TempDir tmp;
  // Official layout: dataset/sequences/05 and dataset/poses/05.txt.
  const fs::path seq_dir = tmp.path() / "dataset" / "sequences" / "05";
  make_sequence(seq_dir, 3, true, false, false);
  write_file(tmp.path() / "dataset" / "poses" / "05.txt", identity_poses(3));
  KittiSequence seq = open_dir(seq_dir.string() + "/");  // a trailing slash must not matter
  ASSERT_TRUE(seq.ground_truth.has_value());
  EXPECT_EQ(seq.ground_truth->file, (tmp.path() / "dataset" / "poses" / "05.txt").string());
  EXPECT_EQ(seq.ground_truth->times, seq.left_camera->times);
  EXPECT_DOUBLE_EQ(seq.ground_truth->T_cam0start_cam0.at(2)[11], 2.0);

  // A poses/ folder inside the sequence wins.
  write_file(seq_dir / "poses" / "mine.txt", identity_poses(3));
  seq = open_dir(seq_dir);
  EXPECT_EQ(seq.ground_truth->file, (seq_dir / "poses" / "mine.txt").string());

  // Two candidates: ambiguous, so none is used and the user is told.
  write_file(seq_dir / "poses" / "other.txt", identity_poses(3));
  seq = open_dir(seq_dir);
  EXPECT_FALSE(seq.ground_truth.has_value());
  ASSERT_FALSE(seq.notices.empty());
  EXPECT_TRUE(contains(seq.notices.back(), "2 .txt files")) << seq.notices.back();

  // The option names one explicitly.
  seq = open_dir(seq_dir, (seq_dir / "poses" / "other.txt").string());
  EXPECT_EQ(seq.ground_truth->file, (seq_dir / "poses" / "other.txt").string());
  EXPECT_THROW(open_dir(seq_dir, (seq_dir / "nope.txt").string()), std::runtime_error);
}

TEST(KittiSequence, GroundTruthErrorsNameThePosesFile) {
  TempDir tmp;
  make_sequence(tmp.path(), 3, true, false, false);
  const fs::path poses = tmp.path() / "poses" / "00.txt";
  write_file(poses, "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n1 0 0 0 0 1 0 0 0 0 1 0\n");
  std::string error = open_error(tmp.path());
  EXPECT_TRUE(contains(error, poses.string() + ":2:")) << error;
  EXPECT_TRUE(contains(error, "expected 12 numbers, found 11")) << error;

  write_file(poses, identity_poses(2));
  error = open_error(tmp.path());
  EXPECT_TRUE(contains(error, poses.string())) << error;
  EXPECT_TRUE(contains(error, "2 poses")) << error;
  EXPECT_TRUE(contains(error, "3 image times")) << error;
}

TEST(KittiSequence, LidarOnlyGroundTruthUsesTheSequenceTimes) {
  TempDir tmp;
  make_sequence(tmp.path(), 3, false, false, true);
  write_file(tmp.path() / "poses" / "00.txt", identity_poses(3));
  const KittiSequence seq = open_dir(tmp.path());
  ASSERT_TRUE(seq.ground_truth.has_value());
  EXPECT_EQ(seq.ground_truth->times, seq.lidar->times);
}

}  // namespace
}  // namespace deckloc::sim
