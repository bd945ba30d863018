#pragma once
// The service's mode, requested over CAN (DL_ModeRequest, decoded by the output task) and read by
// the estimation tasks before each input. The sensors are read, and the logs, health, timing and
// the heartbeat go on, in every mode; besides:
//   Localize       everything runs and the pose goes out on CAN (the mode at start-up);
//   CalibrateOnly  everything runs, but no pose goes out on CAN (the live calibration's time:
//                  the flight computer does not take deckloc's pose then);
//   Standby        the odometries and fusion pause, and no pose goes out on CAN; the live
//                  calibration, without their motions, keeps its estimate (its motion chains
//                  break at the gap by their stamps).
// A paused task takes its inputs off its queue without using them, so nothing backs up. When it
// runs again, the odometries and fusion start from their latest poses (new maps, a new window):
// what happened during the pause was not followed.
#include <atomic>
#include <cstdint>

namespace deckloc::app {

// Values as in the DBC's DL_ModeRequest.Mode table (Maintenance, 3, is not a mode of this build).
enum class ServiceMode : std::uint8_t { kStandby = 0, kLocalize = 1, kCalibrateOnly = 2 };

inline bool estimators_run_in(ServiceMode m) { return m != ServiceMode::kStandby; }
inline bool pose_goes_out_in(ServiceMode m) { return m == ServiceMode::kLocalize; }

inline const char* to_string(ServiceMode m) {
  switch (m) {
    case ServiceMode::kStandby: return "standby";
    case ServiceMode::kLocalize: return "localize";
    case ServiceMode::kCalibrateOnly: return "calibrate-only";
  }
  return "?";
}

// Written by one thread (the output task), read by every estimation task; lock-free. Besides the
// mode it counts the pauses, so that a task which had no input while paused (fusion, whose inputs
// are the paused odometries' motions) still knows at its next input that it was.
class ServiceModeSwitch {
 public:
  void set(ServiceMode m) {
    const ServiceMode old = current();
    // The mode first: a reader that sees a pause's count then sees the mode that caused it.
    mode_.store(static_cast<std::uint8_t>(m), std::memory_order_release);
    if (estimators_run_in(old) && !estimators_run_in(m)) pauses_.fetch_add(1, std::memory_order_release);
  }
  ServiceMode current() const { return static_cast<ServiceMode>(mode_.load(std::memory_order_acquire)); }
  std::uint32_t pauses() const { return pauses_.load(std::memory_order_acquire); }

 private:
  std::atomic<std::uint8_t> mode_{static_cast<std::uint8_t>(ServiceMode::kLocalize)};
  std::atomic<std::uint32_t> pauses_{0};
};

// One task's view of the mode, taken once per input.
class PauseWatch {
 public:
  enum class Step : std::uint8_t {
    kRun,     // runs, as at the input before
    kResume,  // runs, and was paused since the input before: start again at the latest pose
    kPause,   // paused from this input on (report it)
    kPaused,  // still paused
  };
  explicit PauseWatch(const ServiceModeSwitch& mode) : mode_(mode), seen_pauses_(mode.pauses()) {}

  Step next() {
    const std::uint32_t pauses = mode_.pauses();  // before the mode: see ServiceModeSwitch::set
    seen_mode_ = mode_.current();
    const bool missed_pause = pauses != seen_pauses_;
    seen_pauses_ = pauses;
    const bool was_paused = paused_;
    paused_ = !estimators_run_in(seen_mode_);
    if (!paused_) return was_paused || missed_pause ? Step::kResume : Step::kRun;
    return was_paused ? Step::kPaused : Step::kPause;
  }
  ServiceMode mode() const { return seen_mode_; }  // as next() read it

 private:
  const ServiceModeSwitch& mode_;
  std::uint32_t seen_pauses_;
  bool paused_ = false;
  ServiceMode seen_mode_ = ServiceMode::kLocalize;
};

}  // namespace deckloc::app
