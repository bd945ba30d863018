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
//   Maintenance    as Standby, and the live calibration pauses too (no solve); the ground crew
//                  may work on the sensor mounts, so when the mode is left the calibration starts
//                  again from the configured mount, as after a DL_Reset of it.
// A paused task takes its inputs off its queue without using them, so nothing backs up. When it
// runs again, the odometries and fusion start from their latest poses (new maps, a new window):
// what happened during the pause was not followed.
#include <atomic>
#include <cstdint>

namespace deckloc::app {

// Values as in the DBC's DL_ModeRequest.Mode table.
enum class ServiceMode : std::uint8_t { kStandby = 0, kLocalize = 1, kCalibrateOnly = 2, kMaintenance = 3 };

inline bool estimators_run_in(ServiceMode m) {
  return m == ServiceMode::kLocalize || m == ServiceMode::kCalibrateOnly;
}
inline bool pose_goes_out_in(ServiceMode m) { return m == ServiceMode::kLocalize; }
inline bool calibration_runs_in(ServiceMode m) { return m != ServiceMode::kMaintenance; }

inline const char* to_string(ServiceMode m) {
  switch (m) {
    case ServiceMode::kStandby: return "standby";
    case ServiceMode::kLocalize: return "localize";
    case ServiceMode::kCalibrateOnly: return "calibrate-only";
    case ServiceMode::kMaintenance: return "maintenance";
  }
  return "?";
}

// Written by one thread (the output task), read by every estimation task; lock-free. Besides the
// mode it counts the pauses and the maintenance periods, so that a task which had no input or
// period while paused (fusion, whose inputs are the paused odometries' motions; the calibration,
// whose period may not fall inside a short maintenance) still knows afterwards that it was.
class ServiceModeSwitch {
 public:
  void set(ServiceMode m) {
    const ServiceMode old = current();
    // The mode first: a reader that sees a pause's count then sees the mode that caused it.
    mode_.store(static_cast<std::uint8_t>(m), std::memory_order_release);
    if (estimators_run_in(old) && !estimators_run_in(m)) pauses_.fetch_add(1, std::memory_order_release);
    if (calibration_runs_in(old) && !calibration_runs_in(m)) maintenances_.fetch_add(1, std::memory_order_release);
  }
  ServiceMode current() const { return static_cast<ServiceMode>(mode_.load(std::memory_order_acquire)); }
  std::uint32_t pauses() const { return pauses_.load(std::memory_order_acquire); }
  std::uint32_t maintenances() const { return maintenances_.load(std::memory_order_acquire); }

 private:
  std::atomic<std::uint8_t> mode_{static_cast<std::uint8_t>(ServiceMode::kLocalize)};
  std::atomic<std::uint32_t> pauses_{0};
  std::atomic<std::uint32_t> maintenances_{0};
};

// The live calibration's view of maintenance, taken once per period: whether it may solve now,
// and whether a maintenance period began since it last looked (then it starts again from the
// configured mount once the mode is left).
class MaintenanceWatch {
 public:
  enum class Step : std::uint8_t { kRun, kRestart, kPaused };
  explicit MaintenanceWatch(const ServiceModeSwitch& mode) : mode_(mode), seen_(mode.maintenances()) {}

  Step next() {
    const std::uint32_t maintenances = mode_.maintenances();  // before the mode, as in PauseWatch
    if (!calibration_runs_in(mode_.current())) return Step::kPaused;
    if (maintenances == seen_) return Step::kRun;
    seen_ = maintenances;
    return Step::kRestart;
  }

 private:
  const ServiceModeSwitch& mode_;
  std::uint32_t seen_;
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
