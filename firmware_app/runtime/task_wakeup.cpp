#include "firmware_app/runtime/task_wakeup.hpp"

#include <cerrno>
#include <ctime>

namespace deckloc::app {

bool TaskWakeup::wait_until(TimeNs deadline) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(deadline % kNsPerSecond);
  for (;;) {
    if (sem_clockwait(&sem_, CLOCK_MONOTONIC, &ts) == 0) return true;
    if (errno != EINTR) return false;  // ETIMEDOUT
  }
}

void TaskWakeup::wait() {
  while (sem_wait(&sem_) != 0 && errno == EINTR) {
  }
}

}  // namespace deckloc::app
