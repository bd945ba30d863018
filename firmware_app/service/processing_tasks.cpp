#include "firmware_app/service/processing_tasks.hpp"

#include "firmware_app/service/task_loop.hpp"

namespace deckloc::app {

void run_fusion_task(Pipeline& p) {
  run_queue_task(p, TaskId::kFusion, [&p]() -> std::optional<TimeNs> {
    OdometryMessage odo;
    if (p.odometry_queue.pop(odo)) return odo.to_stamp;
    hal::ImuSample imu;
    if (p.imu_queue.pop(imu)) return imu.stamp;
    return std::nullopt;
  });
}

void run_calibration_task(Pipeline& p) {
  run_periodic_task(p, TaskId::kCalibration, [&p]() { return p.clock.now(); });
}

}  // namespace deckloc::app
