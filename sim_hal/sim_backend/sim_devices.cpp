#include "sim_hal/sim_backend/sim_devices.hpp"

#include <algorithm>
#include <cstring>

#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::sim {
namespace {

// The stream ends at the scenario's duration: a sample is due while its time is within it.
std::optional<TimeNs> due_within(std::uint64_t k, double rate_hz, double duration_s) {
  const TimeNs t = sample_time_ns(k, rate_hz);
  if (to_seconds(t) > duration_s) return std::nullopt;
  return t;
}

void copy_image(const hal::ImageBuffer& from, hal::ImageBuffer& to) {
  to.resize(from.width(), from.height());
  std::memcpy(to.data(), from.data(),
              static_cast<std::size_t>(from.width()) * static_cast<std::size_t>(from.height()));
}

}  // namespace

SimStereoCamera::SimStereoCamera(std::shared_ptr<const SimWorldState> state)
    : state_(std::move(state)), renderer_(state_->scenario().camera) {
  const auto pixels = static_cast<std::size_t>(state_->scenario().camera.width_px) *
                      static_cast<std::size_t>(state_->scenario().camera.height_px);
  last_left_ = hal::ImageBuffer(pixels);
  last_right_ = hal::ImageBuffer(pixels);
}

hal::CameraInfo SimStereoCamera::info() const {
  const StereoCameraModel& c = state_->scenario().camera;
  hal::CameraInfo info;
  info.width = c.width_px;
  info.height = c.height_px;
  info.fx = c.fx();
  info.fy = c.fy();
  info.cx = c.cx_px;
  info.cy = c.cy_px;
  info.baseline_m = c.baseline_m;
  info.has_right = true;
  return info;
}

std::optional<TimeNs> SimStereoCamera::next_sample_time() {
  return due_within(next_frame_, state_->scenario().camera.rate_hz, state_->duration_s());
}

hal::ReadStatus SimStereoCamera::read(hal::StereoFrame& out) {
  const std::optional<TimeNs> stamp = next_sample_time();
  if (!stamp) return hal::ReadStatus::kEndOfStream;
  const double t = to_seconds(*stamp);
  out.stamp = *stamp;
  out.seq = next_frame_;
  if (have_last_ && state_->fault_at(SimFaultKind::kCameraFreeze, t) != nullptr) {
    copy_image(last_left_, out.left);  // a frozen driver delivers the old image, new stamp
    copy_image(last_right_, out.right);
  } else {
    try {
      renderer_.render(state_->world(), state_->sea_at(t), state_->T_D_camera(t),
                       state_->lighting_at(t),
                       state_->sample_seed(static_cast<std::uint64_t>(SeedStream::kCamera), next_frame_),
                       out.left, out.right);
    } catch (const std::exception& e) {
      ++next_frame_;
      error_ = std::string("camera frame ") + std::to_string(out.seq) + ": " + e.what();
      return hal::ReadStatus::kError;
    }
    copy_image(out.left, last_left_);
    copy_image(out.right, last_right_);
    have_last_ = true;
  }
  ++next_frame_;
  return hal::ReadStatus::kOk;
}

SimLidar::SimLidar(std::shared_ptr<const SimWorldState> state)
    : state_(std::move(state)), lidar_(state_->scenario().lidar) {
  textures_.update(state_->world().materials());
}

hal::LidarInfo SimLidar::info() const {
  const SpinningLidarConfig& c = state_->scenario().lidar;
  hal::LidarInfo info;
  info.beams = c.beams;
  info.rate_hz = c.rate_hz;
  info.min_range_m = c.min_range_m;
  info.max_range_m = c.max_range_m;
  return info;
}

// A sweep that starts inside a dropout interval never reaches the bus.
void SimLidar::skip_dropped_sweeps() {
  const double rate = state_->scenario().lidar.rate_hz;
  while (state_->fault_at(SimFaultKind::kLidarDropout, to_seconds(sample_time_ns(next_sweep_, rate)))) {
    ++next_sweep_;
  }
}

std::optional<TimeNs> SimLidar::next_sample_time() {
  skip_dropped_sweeps();
  const SpinningLidarConfig& c = state_->scenario().lidar;
  // The scan is complete (and delivered) when its sweep ends; it must end within the run.
  const std::optional<TimeNs> start = due_within(next_sweep_ + 1, c.rate_hz, state_->duration_s());
  if (!start) return std::nullopt;
  return sample_time_ns(next_sweep_, c.rate_hz);
}

std::optional<TimeNs> SimLidar::next_available_time() {
  if (!next_sample_time()) return std::nullopt;
  return sample_time_ns(next_sweep_ + 1, state_->scenario().lidar.rate_hz);
}

hal::ReadStatus SimLidar::read(hal::LidarScan& out) {
  const std::optional<TimeNs> stamp = next_sample_time();
  if (!stamp) return hal::ReadStatus::kEndOfStream;
  const std::uint64_t sweep = next_sweep_++;
  const SimWorldState& s = *state_;
  const LidarScanStats stats = lidar_.scan(
      s.world(), s.sea_at(to_seconds(*stamp)), to_seconds(*stamp),
      [&s](double t) { return s.T_D_lidar(t); },
      s.sample_seed(static_cast<std::uint64_t>(SeedStream::kLidar), sweep), out, &textures_);
  out.seq = sweep;
  if (stats.dropped_full > 0) {
    error_ = "lidar sweep " + std::to_string(sweep) + ": " + std::to_string(stats.dropped_full) +
             " returns did not fit the scan buffer of " + std::to_string(out.capacity()) +
             " points (raise sensors.lidar.max_points)";
    return hal::ReadStatus::kError;
  }
  return hal::ReadStatus::kOk;
}

SimImu::SimImu(std::shared_ptr<const SimWorldState> state)
    : state_(std::move(state)),
      model_(state_->scenario().imu, [s = state_.get()](double t) {
        return motion::compose(s->trajectory().body_in_world(t), motion::stationary(s->scenario().T_body_imu));
      }) {}

std::optional<TimeNs> SimImu::next_sample_time() {
  return due_within(next_index_, state_->scenario().imu.rate_hz, state_->duration_s());
}

hal::ReadStatus SimImu::read(hal::ImuSample& out) {
  const std::optional<TimeNs> stamp = next_sample_time();
  if (!stamp) return hal::ReadStatus::kEndOfStream;
  const motion::ImuSample sample = model_.next();
  ++next_index_;
  out.stamp = *stamp;
  for (int i = 0; i < 3; ++i) {
    out.specific_force[i] = sample.measured.specific_force_B[i];
    out.angular_rate[i] = sample.measured.angular_rate_B[i];
  }
  return hal::ReadStatus::kOk;
}

SimGroundTruth::SimGroundTruth(std::shared_ptr<const SimWorldState> state) : state_(std::move(state)) {}

std::optional<TimeNs> SimGroundTruth::next_sample_time() {
  return due_within(next_index_, state_->scenario().ground_truth_rate_hz, state_->duration_s());
}

hal::ReadStatus SimGroundTruth::read(hal::PoseStamped& out) {
  const std::optional<TimeNs> stamp = next_sample_time();
  if (!stamp) return hal::ReadStatus::kEndOfStream;
  ++next_index_;
  out.stamp = *stamp;
  out.pose = pose_from_isometry(state_->trajectory().T_D_B(to_seconds(*stamp)));
  return hal::ReadStatus::kOk;
}

}  // namespace deckloc::sim
