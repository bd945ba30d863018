#pragma once
#include "hal/time.hpp"

namespace deckloc::hal {

// The clock the real-time loop runs on. In real-time mode it is the monotonic wall clock; in
// lock-step mode it is a simulated clock that only moves when the loop advances it, which is what
// makes a simulated run deterministic.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual TimeNs now() const = 0;
  // Returns once now() >= t (immediately if already past).
  virtual void sleep_until(TimeNs t) = 0;
};

}  // namespace deckloc::hal
