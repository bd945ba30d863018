#pragma once
#include "hal/clock.hpp"

namespace deckloc::drivers {

// CLOCK_MONOTONIC, with absolute-time sleeps so periodic tasks do not accumulate drift.
class MonotonicClock final : public hal::Clock {
 public:
  TimeNs now() const override;
  void sleep_until(TimeNs t) override;
};

}  // namespace deckloc::drivers
