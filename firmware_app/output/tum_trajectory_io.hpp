#pragma once
// Trajectories as TUM RGB-D text files, one pose a line: "t tx ty tz qx qy qz qw" (seconds,
// metres, unit quaternion x y z w of T_world_body), '#' comment lines allowed. This is the format
// evo and every SLAM tool read, and what `deckloc run` writes (fused.tum, vo.tum, ...).
#include <cstddef>
#include <fstream>
#include <string>

#include "estimation/evaluation/trajectory.hpp"

namespace deckloc::app {

// Reads a whole TUM file. Comment ('#') and blank lines are skipped; every other line must hold
// exactly 8 finite numbers, a quaternion of non-negligible norm (it is normalised) and a time not
// earlier than the previous line's. Any violation throws std::runtime_error "FILE:LINE: what:
// 'offending text'", so a bad file is fixed in one look rather than evaluated wrongly.
est::Trajectory read_tum_trajectory(const std::string& path);

// Writes poses as they come, at fixed precision: 9 decimals for time (1 ns, the clock's
// resolution), 6 for position (1 um) and 9 for the quaternion (~2e-9 rad), so a file read back
// gives the same poses to that precision. Quaternions are written with qw >= 0 (q and -q are the
// same rotation; one sign makes files diffable). I/O errors throw std::runtime_error and poses the
// reader would reject (non-finite, time going backwards) std::invalid_argument, both naming the
// file.
class TumTrajectoryWriter {
 public:
  static constexpr int kTimeDecimals = 9;
  static constexpr int kPositionDecimals = 6;
  static constexpr int kQuaternionDecimals = 9;

  // Creates or truncates `path` and writes the header comment; `description`, if given, follows
  // as further comment lines (one per '\n'-separated line), e.g. which estimator produced it.
  explicit TumTrajectoryWriter(const std::string& path, const std::string& description = {});
  // Closes the file but cannot report a failure from a destructor: call close() to know.
  ~TumTrajectoryWriter();

  TumTrajectoryWriter(const TumTrajectoryWriter&) = delete;
  TumTrajectoryWriter& operator=(const TumTrajectoryWriter&) = delete;
  TumTrajectoryWriter(TumTrajectoryWriter&&) = default;
  TumTrajectoryWriter& operator=(TumTrajectoryWriter&&) = default;

  void append(const est::TimedPose& pose);
  // Flushes and closes; throws if any write failed. Appending after close() throws.
  void close();

  const std::string& path() const { return path_; }
  std::size_t poses_written() const { return poses_written_; }

 private:
  std::string path_;
  std::ofstream file_;
  std::size_t poses_written_ = 0;
  double last_time_s_ = 0.0;
};

// Writes a whole trajectory: open, header, every pose, close.
void write_tum_trajectory(const std::string& path, const est::Trajectory& trajectory,
                          const std::string& description = {});

}  // namespace deckloc::app
