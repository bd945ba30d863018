#pragma once
// Threads of the static task table: each is started with its CPU pinning and SCHED_FIFO priority
// from the config. Where the process may not do that (no CAP_SYS_NICE, a container, fewer CPUs)
// it says so once per thread on stderr and runs with normal scheduling: the service keeps working.
#include <functional>
#include <string>
#include <thread>

#include "firmware_app/config/config_types.hpp"

namespace deckloc::app {

struct ThreadPlacement {
  bool pinned = false;    // affinity applied as configured
  bool realtime = false;  // SCHED_FIFO applied as configured
  std::string warning;    // why not, when one of them failed
};

// Applies the thread-table row to the calling thread.
ThreadPlacement apply_thread_config(const ThreadConfig& cfg);

// Starts a thread that applies `cfg` to itself, then runs `body`.
std::thread start_task_thread(const ThreadConfig& cfg, std::function<void()> body,
                              ThreadPlacement* placement_out);

// mlockall(MCL_CURRENT | MCL_FUTURE) so page faults never stall the loop; returns a warning when
// not permitted (empty on success).
std::string lock_process_memory();

}  // namespace deckloc::app
