#pragma once
// The output task: the only writer of the run's files. It drains the output queue (every period
// in real time; on every record in lock-step) and writes trajectories, health and timing rows.
// File I/O therefore never happens on an estimation thread.
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "firmware_app/service/pipeline.hpp"

namespace deckloc::app {

class TumTrajectoryWriter;
class PoseUncertaintyCsvWriter;
namespace can {
class CanOutput;
struct CanRunSummary;
}

// The true T_camera_lidar at a data time, when the input knows it (the simulator): for the true_*
// columns of extrinsic.csv only, never an input of an estimate.
using TrueExtrinsicSource = std::function<std::optional<hal::Pose3>(TimeNs)>;

class OutputTask {
 public:
  // Opens the output files in `out_dir` (which must exist); throws std::runtime_error naming the
  // file that cannot be written.
  OutputTask(Pipeline& pipeline, const std::string& out_dir, TrueExtrinsicSource true_extrinsic = {});
  ~OutputTask();
  void run();
  std::uint64_t records_written() const { return records_written_; }
  // The CAN output's counts over the run (when can.enabled); read after the task ended.
  std::optional<can::CanRunSummary> can_summary() const;

 private:
  void drain();
  void write(const OutputRecord& record);
  void write_trajectory(const TrajectorySample& s);
  void write_health(const HealthSample& h);
  void write_estimator_health(const EstimatorHealthSample& h);
  void write_fusion_health(const FusionHealthSample& h);
  void write_extrinsic(const ExtrinsicSample& e);
  void write_calibration_health(const ExtrinsicSample& e);
  void write_overlay();
  void write_health_row(TimeNs stamp, const char* source, const char* state, const char* reason);
  void write_timing(const TimingSample& t);
  void flush();

  Pipeline& p_;
  std::unique_ptr<TumTrajectoryWriter> groundtruth_;
  std::unique_ptr<TumTrajectoryWriter> fused_;  // fused.tum, when fusion runs
  std::unique_ptr<TumTrajectoryWriter> predicted_;  // predicted.tum, when fusion has a camera
  // fused_uncertainty.csv and predicted_uncertainty.csv beside the two above
  std::unique_ptr<PoseUncertaintyCsvWriter> fused_uncertainty_, predicted_uncertainty_;
  std::unique_ptr<TumTrajectoryWriter> visual_odometry_;  // vo.tum, when visual odometry runs
  std::unique_ptr<TumTrajectoryWriter> lidar_odometry_;  // lo.tum, when lidar odometry runs
  std::unique_ptr<can::CanOutput> can_;  // when can.enabled: poses and status over SocketCAN
  std::ofstream health_csv_, timing_csv_, extrinsic_csv_;
  std::string out_dir_, health_path_, timing_path_, extrinsic_path_;
  TrueExtrinsicSource true_extrinsic_;
  TimeNs last_stamp_ = 0;  // newest data time written (stamps the overlay's health row)
  std::optional<CalibrationStatus> last_calibration_status_;  // as last written to health.csv
  std::uint64_t records_written_ = 0;
};

}  // namespace deckloc::app
