#include "firmware_app/runtime/realtime_thread.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cstring>
#include <future>

namespace deckloc::app {

ThreadPlacement apply_thread_config(const ThreadConfig& cfg) {
  ThreadPlacement p;
  // Kernel thread names are limited to 15 characters.
  constexpr std::size_t kMaxThreadName = 15;
  pthread_setname_np(pthread_self(), cfg.name.substr(0, kMaxThreadName).c_str());

  if (cfg.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cfg.cpu, &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    p.pinned = rc == 0;
    if (rc != 0) {
      p.warning += "cannot pin to cpu " + std::to_string(cfg.cpu) + " (" + std::strerror(rc) + ")";
    }
  } else {
    p.pinned = true;  // nothing asked
  }

  if (cfg.priority > 0) {
    sched_param sp{};
    sp.sched_priority = cfg.priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    p.realtime = rc == 0;
    if (rc != 0) {
      if (!p.warning.empty()) p.warning += "; ";
      p.warning += "cannot set SCHED_FIFO priority " + std::to_string(cfg.priority) + " (" +
                   std::strerror(rc) + "), running with normal scheduling";
    }
  } else {
    p.realtime = true;  // normal scheduling asked
  }
  return p;
}

std::thread start_task_thread(const ThreadConfig& cfg, std::function<void()> body,
                              ThreadPlacement* placement_out) {
  std::promise<ThreadPlacement> placed;
  std::future<ThreadPlacement> result = placed.get_future();
  std::thread t([cfg, body = std::move(body), &placed]() mutable {
    placed.set_value(apply_thread_config(cfg));
    body();
  });
  const ThreadPlacement p = result.get();  // the thread is placed before the loop starts
  if (placement_out != nullptr) *placement_out = p;
  return t;
}

std::string lock_process_memory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return {};
  return std::string("cannot lock memory (mlockall: ") + std::strerror(errno) +
         "); page faults may delay the loop";
}

}  // namespace deckloc::app
