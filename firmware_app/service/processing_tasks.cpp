#include "firmware_app/service/processing_tasks.hpp"

#include "firmware_app/service/task_loop.hpp"

namespace deckloc::app {

void run_calibration_task(Pipeline& p) {
  run_periodic_task(p, TaskId::kCalibration, [&p]() { return p.clock.now(); });
}

}  // namespace deckloc::app
