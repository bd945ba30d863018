#pragma once
// What the CAN publisher's tests share: a bus that records what is sent and plays back what is
// received, the service figures, poses of a stream, decoding the recorded frames of one message.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "firmware_app/can/can_publisher.hpp"

namespace deckloc::app::can::test {

class RecordingBus final : public hal::CanBus {
 public:
  hal::CanStatus send(const hal::CanFrame& f) override {
    sent.push_back(f);
    return status;
  }
  hal::CanStatus receive(hal::CanFrame& f) override {
    if (inbox.empty()) return hal::CanStatus::kNoFrame;
    f = inbox.front();
    inbox.erase(inbox.begin());
    return hal::CanStatus::kOk;
  }
  const std::string& error() const override { return error_text; }
  std::uint64_t tx_dropped() const override { return dropped; }
  std::vector<hal::CanFrame> sent, inbox;
  hal::CanStatus status = hal::CanStatus::kOk;
  std::string error_text = "bus test error";
  std::uint64_t dropped = 0;
};

class NoFigures final : public ServiceFigures {
 public:
  std::size_t task_count() const override { return 6; }
  TaskFigures task(std::size_t i) const override {
    return {0.5 * static_cast<double>(i), 1.0, 2.0, i};
  }
  std::size_t queue_count() const override { return 5; }
  QueueFigures queue(std::size_t i) const override { return {10 * i, i}; }
};

inline TrajectorySample pose_at(double t, double x, double y, double yaw_deg,
                                TrajectoryStream s = TrajectoryStream::kLidar) {
  TrajectorySample p;
  p.stream = s;
  p.pose.stamp = from_seconds(t);
  p.pose.pose.translation = {x, y, 0.25};
  const double h = 0.5 * yaw_deg * M_PI / 180.0;
  p.pose.pose.quaternion_xyzw = {0, 0, std::sin(h), std::cos(h)};
  return p;
}

inline std::vector<DecodedFrame> decoded_with_id(const RecordingBus& bus, MessageId id) {
  std::vector<DecodedFrame> out;
  for (const hal::CanFrame& f : bus.sent) {
    DecodedFrame d;
    EXPECT_EQ(decode(f, d), DecodeStatus::kOk);
    if (f.id == static_cast<std::uint32_t>(id)) out.push_back(d);
  }
  return out;
}

inline CanConfig lidar_config() {
  CanConfig c;
  c.enabled = true;
  c.pose_stream = CanPoseStream::kLidar;
  return c;
}

// A fused pose with its quality: standard deviations of deck x, y and the heading, which
// sensors it rests on, and the state those make.
inline TrajectorySample fused_at(double t, double var_x, double var_y, double yaw_sigma_deg,
                                 bool camera, bool lidar) {
  TrajectorySample p = pose_at(t, 10.0 * t, 0, 0, TrajectoryStream::kFused);
  p.quality.known = true;
  p.quality.position_covariance = {var_x, 0.001, 0.0, var_y, 0.0, 1e-4};
  const double yaw_sigma = yaw_sigma_deg * M_PI / 180.0;
  p.quality.yaw_variance = yaw_sigma * yaw_sigma;
  p.quality.camera_used = camera;
  p.quality.lidar_used = lidar;
  p.quality.coasted = !camera && !lidar;
  return p;
}

}  // namespace deckloc::app::can::test
