#pragma once
// The `can:` section: deckloc's pose and status on a SocketCAN interface, in the messages of
// config/deckloc.dbc. Off by default so that runs on machines without CAN need nothing.
#include <string>

namespace deckloc::app {

// kPredicted: fusion's forward prediction at output.pose_rate_hz (the fused nodes themselves while
// the camera cannot carry them forward).
enum class CanPoseStream { kFused, kLidar, kVisual, kPredicted };

struct CanConfig {
  bool enabled = false;
  std::string interface = "can0";  // 1-15 characters: can0, vcan0, ...
  bool fd = false;                 // open the socket for CAN FD (the messages stay classic)
  CanPoseStream pose_stream =
      CanPoseStream::kFused;  // fused|lidar|visual|predicted: which estimate is sent
  // Rates (Hz). The pose group (DL_PoseTime/Position/Attitude) with DL_Velocity and DL_PoseQuality
  // goes out with each new pose of the stream, at most at pose_rate_hz; the others are periodic.
  double pose_rate_hz = 10.0;         // (0, 1000]
  double health_rate_hz = 5.0;        // (0, 100] DL_SensorHealth
  double calibration_rate_hz = 1.0;   // (0, 100] DL_CalibrationStatus
  double timing_rate_hz = 10.0;       // (0, 100] DL_TaskTiming, one task per frame
  double queue_rate_hz = 10.0;        // (0, 100] DL_QueueDrops, one queue per frame
  double heartbeat_rate_hz = 10.0;    // (0, 100] DL_Heartbeat
  int tx_queue_frames = 64;           // [1, 4096] frames waiting while the kernel queue is full
  double tx_deadline_ms = 50.0;       // (0, 10000] a waiting frame older than this is dropped
  double reconnect_interval_ms = 500; // (0, 60000] between reopen attempts while the link is down
};

}  // namespace deckloc::app
