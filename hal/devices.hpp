#pragma once
// Pure interfaces, one per device class. A backend (sim_hal/, drivers/, replay) implements them;
// the loop in firmware_app/ is the only user. estimation/ never includes this file.
#include <cstdint>
#include <optional>
#include <string>

#include "hal/geometry_types.hpp"
#include "hal/messages.hpp"

namespace deckloc::hal {

enum class ReadStatus {
  kOk,           // a sample was written into the caller's buffer
  kNotReady,     // nothing due yet
  kEndOfStream,  // the source has no more samples (end of a recording)
  kError,        // this sample could not be read; error() says why, the stream goes on
};

// Every device delivers samples in time order. In lock-step mode the loop asks when the next one
// is due and advances the simulated clock to it; in real-time mode it sleeps until then.
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  // Capture time of the next sample (its stamp), or nullopt when the stream has ended.
  virtual std::optional<TimeNs> next_sample_time() = 0;
  // When the next sample can reach the service: its capture time for a camera frame or an IMU
  // sample, but the end of the sweep for a spinning lidar, whose scan is stamped at the sweep's
  // start and complete only at its end. The loop schedules reads by this time.
  virtual std::optional<TimeNs> next_available_time() { return next_sample_time(); }
  // Why the last read returned kError: names the file/field/value where there is one.
  virtual const std::string& error() const = 0;
};

struct CameraInfo {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // rectified pinhole, pixels
  double baseline_m = 0;                  // 0 when there is no right camera
  bool has_right = false;
};

struct LidarInfo {
  int beams = 0;  // 0 when the rings are not known and must be recovered from elevation
  double rate_hz = 0;
  double min_range_m = 0, max_range_m = 0;
};

class StereoCamera : public SampleSource {
 public:
  virtual CameraInfo info() const = 0;
  // Fills `out` with the next frame. The buffers in `out` are preallocated; never allocates.
  virtual ReadStatus read(StereoFrame& out) = 0;
};

class Lidar : public SampleSource {
 public:
  virtual LidarInfo info() const = 0;
  virtual ReadStatus read(LidarScan& out) = 0;
  // Every lidar states it: the sweep's end, after its stamp (see SampleSource).
  std::optional<TimeNs> next_available_time() override = 0;
};

class Imu : public SampleSource {
 public:
  virtual ReadStatus read(ImuSample& out) = 0;
};

// Ground truth is not a sensor: it exists in the simulator and in datasets with poses, and goes to
// the outputs only.
class GroundTruth : public SampleSource {
 public:
  virtual ReadStatus read(PoseStamped& out) = 0;
};

enum class CanStatus { kOk, kWouldBlock, kNoFrame, kError };

class CanBus {
 public:
  virtual ~CanBus() = default;
  virtual CanStatus send(const CanFrame& frame) = 0;
  virtual CanStatus receive(CanFrame& frame) = 0;
  virtual const std::string& error() const = 0;
  // Periodic upkeep: retry queued frames, expire old ones, reconnect (SocketCAN). Every cycle.
  virtual void service() {}
  // Frames the backend dropped without sending them (deadline, full queue, refused).
  virtual std::uint64_t tx_dropped() const { return 0; }
};

// What the backend knows about the rig at start-up: intrinsics from the dataset or the simulator,
// and the initial camera-lidar extrinsic if it has one (KITTI's Tr, the simulator's mount).
struct RigDescription {
  std::optional<CameraInfo> camera;
  std::optional<LidarInfo> lidar;
  std::optional<Pose3> T_camera_lidar;
  bool has_imu = false;
  bool has_ground_truth = false;
};

// A backend bundles the devices of one data source. Devices it does not have are nullptr.
class Backend {
 public:
  virtual ~Backend() = default;
  virtual const char* name() const = 0;
  virtual RigDescription rig() const = 0;
  virtual StereoCamera* stereo_camera() = 0;
  virtual Lidar* lidar() = 0;
  virtual Imu* imu() = 0;
  virtual GroundTruth* ground_truth() = 0;
};

}  // namespace deckloc::hal
