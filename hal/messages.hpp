#pragma once
// Fixed-size, timestamped message types that flow from a HAL backend into the loop. Variable
// payloads (images, lidar points) live in storage sized once at start-up; see ImageBuffer and
// LidarScan::reserve.
#include <array>
#include <cstdint>
#include <vector>

#include "hal/geometry_types.hpp"
#include "hal/image_buffer.hpp"
#include "hal/time.hpp"

namespace deckloc::hal {

// A rectified stereo pair (or a single rectified image when the rig has one camera).
struct StereoFrame {
  TimeNs stamp = 0;        // capture time of both images (they are synchronised)
  std::uint64_t seq = 0;   // index in the source stream
  ImageBuffer left;
  ImageBuffer right;       // empty when the rig has no right camera
};

// Sentinel for a lidar point whose ring is not known (e.g. KITTI .bin scans).
inline constexpr std::uint16_t kRingUnknown = 0xFFFF;

struct LidarPoint {
  float x = 0.f, y = 0.f, z = 0.f;  // lidar frame, metres
  float intensity = 0.f;            // sensor-reported reflectivity, 0..1
  float time_offset_s = 0.f;        // capture time relative to LidarScan::stamp
  std::uint16_t ring = kRingUnknown;
};

// One sweep of a spinning lidar. stamp is the start of the sweep; every point carries its own
// offset so consumers can deskew.
class LidarScan {
 public:
  TimeNs stamp = 0;
  TimeNs sweep_duration = 0;
  std::uint64_t seq = 0;

  // Allocates storage for the largest scan the configuration allows. Called at start-up only.
  void reserve(std::size_t capacity) { points_.reserve(capacity); }
  std::size_t capacity() const { return points_.capacity(); }
  std::size_t size() const { return points_.size(); }
  void clear() { points_.clear(); }
  // Never reallocates: returns false when the scan is full so the caller can count the loss.
  bool push_back(const LidarPoint& p) {
    if (points_.size() == points_.capacity()) return false;
    points_.push_back(p);
    return true;
  }
  const LidarPoint* begin() const { return points_.data(); }
  const LidarPoint* end() const { return points_.data() + points_.size(); }
  const LidarPoint& operator[](std::size_t i) const { return points_[i]; }
  LidarPoint& operator[](std::size_t i) { return points_[i]; }

 private:
  std::vector<LidarPoint> points_;
};

// 6-axis IMU: specific force and angular rate in the IMU frame.
struct ImuSample {
  TimeNs stamp = 0;
  std::array<double, 3> specific_force{};  // m/s^2
  std::array<double, 3> angular_rate{};    // rad/s
};

// A pose known from outside the estimators (simulator truth, dataset ground truth). It flows to
// the outputs and evaluation only; no estimator ever receives it.
struct PoseStamped {
  TimeNs stamp = 0;
  Pose3 pose;  // T_deck_body
};

inline constexpr std::size_t kCanMaxPayload = 64;  // CAN FD; classic frames use up to 8

struct CanFrame {
  TimeNs stamp = 0;
  std::uint32_t id = 0;
  bool extended_id = false;
  bool fd = false;
  std::uint8_t length = 0;
  std::array<std::uint8_t, kCanMaxPayload> data{};
};

}  // namespace deckloc::hal
