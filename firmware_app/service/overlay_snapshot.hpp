#pragma once
// One lidar scan and the camera frame nearest its mid-sweep, copied once during a run for
// overlay.png (run_report_overlay.hpp), into buffers allocated at start-up. The acquisition task
// fills it (it is the only one that sees both streams before their pool slots are recycled); the
// output task draws it at the end of the run with the calibration's latest estimate.
#include <atomic>
#include <cstring>

#include "hal/messages.hpp"

namespace deckloc::app {

class OverlaySnapshot {
 public:
  // `take_at` is a data time: the first scan stamped at or after it is taken.
  OverlaySnapshot(std::size_t image_pixels, std::size_t max_points, bool enabled)
      : enabled_(enabled), image_(enabled ? image_pixels : 0) {
    if (enabled_) scan_.reserve(max_points);
  }

  // Acquisition thread only.
  void offer_scan(const hal::LidarScan& scan, TimeNs take_at) {
    if (!enabled_ || have_scan_ || scan.stamp < take_at) return;
    scan_.clear();
    scan_.stamp = scan.stamp;
    scan_.sweep_duration = scan.sweep_duration;
    scan_.seq = scan.seq;
    for (const hal::LidarPoint& p : scan) scan_.push_back(p);
    have_scan_ = true;
  }
  // The first frame at or after the taken scan's mid-sweep (acquisition thread only).
  void offer_frame(const hal::StereoFrame& frame) {
    if (!enabled_ || !have_scan_ || ready_.load(std::memory_order_relaxed)) return;
    if (frame.stamp < scan_.stamp + scan_.sweep_duration / 2) return;
    if (!image_.resize(frame.left.width(), frame.left.height())) return;
    std::memcpy(image_.data(), frame.left.data(),
                static_cast<std::size_t>(frame.left.width()) * static_cast<std::size_t>(frame.left.height()));
    frame_stamp_ = frame.stamp;
    ready_.store(true, std::memory_order_release);
  }

  // Any thread: true once both are copied; they never change afterwards.
  bool ready() const { return ready_.load(std::memory_order_acquire); }
  const hal::ImageBuffer& image() const { return image_; }
  const hal::LidarScan& scan() const { return scan_; }
  TimeNs frame_stamp() const { return frame_stamp_; }

 private:
  bool enabled_;
  hal::ImageBuffer image_;
  hal::LidarScan scan_;
  TimeNs frame_stamp_ = 0;
  bool have_scan_ = false;
  std::atomic<bool> ready_{false};
};

}  // namespace deckloc::app
