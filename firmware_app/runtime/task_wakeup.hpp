#pragma once
// Wakes a task when work arrives: a POSIX counting semaphore, so a post is cheap, never blocks the
// poster, and is safe from a signal handler (used to stop tasks on SIGINT).
#include <semaphore.h>

#include "hal/time.hpp"

namespace deckloc::app {

class TaskWakeup {
 public:
  TaskWakeup() { sem_init(&sem_, 0, 0); }
  ~TaskWakeup() { sem_destroy(&sem_); }
  TaskWakeup(const TaskWakeup&) = delete;
  TaskWakeup& operator=(const TaskWakeup&) = delete;

  void post() { sem_post(&sem_); }
  // Waits for a post or until `deadline` on CLOCK_MONOTONIC; returns true if posted.
  bool wait_until(TimeNs deadline);
  void wait();

 private:
  sem_t sem_{};
};

}  // namespace deckloc::app
