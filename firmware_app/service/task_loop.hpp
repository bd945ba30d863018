#pragma once
// The two shapes a task loop takes, shared by every task so that wake-up, timing, in-flight
// accounting and shutdown are written once.
#include <optional>
#include <utility>

#include "firmware_app/runtime/task_stats.hpp"
#include "firmware_app/service/pipeline.hpp"

namespace deckloc::app {

// Times one activation and reports it: to the task's counters, and to timing.csv through the
// output queue (except for the output task itself, whose records would feed back into it).
inline void record_activation(Pipeline& p, TaskId id, TimeNs data_stamp, TimeNs wall_ns,
                              TimeNs cpu_ns) {
  const bool slipped = p.stats_of(id).record(wall_ns, cpu_ns);
  if (id == TaskId::kOutput) return;
  TimingSample t;
  t.task = static_cast<std::uint8_t>(index_of(id));
  t.data_stamp = data_stamp;
  t.wall_ns = wall_ns;
  t.cpu_ns = cpu_ns;
  t.slipped = slipped;
  p.send_output(t);
}

// What one wake-up of a queue task handled: its data time, and whether it was an activation to
// time. A side input only buffered for the next one (the IMU samples the lidar odometry keeps
// for its next scan) is not: 100 Hz of microsecond records would bury the per-scan figures.
struct Handled {
  TimeNs stamp = 0;
  bool timed = true;
};
inline Handled as_handled(TimeNs stamp) { return Handled{stamp, true}; }
inline Handled as_handled(const Handled& h) { return h; }

// A queue-triggered task: one wake-up per message. `handle_one` pops and processes one input
// and returns its data time (or a Handled), or nullopt when there was none (its message was
// dropped by the producer, or the wake-up was the stop signal).
// `after_activation` runs once the activation has been timed and recorded, before its input leaves
// the pipeline: a task that feeds another (lidar odometry -> fusion) hands its messages on there,
// so that in lock-step its own timing record always precedes the consumer's and outputs stay
// byte-identical from run to run.
template <typename HandleOne, typename AfterActivation>
void run_queue_task(Pipeline& p, TaskId id, HandleOne&& handle_one, AfterActivation&& after_activation) {
  TaskWakeup& wakeup = p.wakeups[index_of(id)];
  for (;;) {
    wakeup.wait();
    const TimeNs wall0 = wall_time_ns(), cpu0 = thread_cpu_time_ns();
    const auto result = handle_one();
    if (!result) {
      if (p.stopping.load(std::memory_order_acquire)) return;
      continue;
    }
    const Handled handled = as_handled(*result);
    if (handled.timed) {
      record_activation(p, id, handled.stamp, wall_time_ns() - wall0, thread_cpu_time_ns() - cpu0);
    }
    after_activation();
    p.in_flight.done();
  }
}

template <typename HandleOne>
void run_queue_task(Pipeline& p, TaskId id, HandleOne&& handle_one) {
  run_queue_task(p, id, std::forward<HandleOne>(handle_one), [] {});
}

// A periodic task. Real time: runs every period of the wall clock (a late start counts as a
// deadline slip through its run time). Lock-step: runs when the acquisition scheduler posts it
// at the period in simulated time, and reports back through the in-flight count.
template <typename RunOnce>
void run_periodic_task(Pipeline& p, TaskId id, RunOnce&& run_once) {
  TaskWakeup& wakeup = p.wakeups[index_of(id)];
  const TimeNs period = from_seconds(p.thread_of(id).period_ms * 1e-3);
  TimeNs next = wall_time_ns() + period;
  for (;;) {
    if (p.lock_step) {
      wakeup.wait();
      if (p.stopping.load(std::memory_order_acquire)) return;
    } else {
      const bool posted = wakeup.wait_until(next);
      if (posted && p.stopping.load(std::memory_order_acquire)) return;
      next += period;
    }
    const TimeNs wall0 = wall_time_ns(), cpu0 = thread_cpu_time_ns();
    const TimeNs stamp = run_once();
    record_activation(p, id, stamp, wall_time_ns() - wall0, thread_cpu_time_ns() - cpu0);
    if (p.lock_step) {
      p.in_flight.done();
    } else if (next < wall_time_ns()) {
      next = wall_time_ns() + period;  // overran a whole period: resume the beat, do not burst
    }
  }
}

}  // namespace deckloc::app
