#pragma once
// The simulated clock of lock-step mode: it stands still until the acquisition task moves it to
// the next sample's time, so the run does not depend on how fast the machine is.
#include <atomic>

#include "hal/clock.hpp"

namespace deckloc::app {

class SteppedClock final : public hal::Clock {
 public:
  explicit SteppedClock(TimeNs start = 0) : now_(start) {}
  TimeNs now() const override { return now_.load(std::memory_order_acquire); }
  // Advances the clock (never backwards); only the acquisition task calls this.
  void sleep_until(TimeNs t) override {
    if (t > now_.load(std::memory_order_relaxed)) now_.store(t, std::memory_order_release);
  }

 private:
  std::atomic<TimeNs> now_;
};

}  // namespace deckloc::app
