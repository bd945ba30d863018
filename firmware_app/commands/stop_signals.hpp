#pragma once
#include <atomic>

namespace deckloc::app {

// SIGINT and SIGTERM set this flag (async-signal-safe); the acquisition task checks it between
// samples and the run ends cleanly with every output flushed. A second signal exits at once.
const std::atomic<bool>& install_stop_signal_handlers();

}  // namespace deckloc::app
