#pragma once
// The tasks downstream of acquisition. Each is a loop that waits on its wake-up, handles one
// input, records its run time, and reports that the input has left the pipeline.
//
// The estimators plug in here as their issues land (visual odometry #5, lidar odometry #4,
// calibration #6, fusion #7); until then these tasks consume their inputs, release the pool
// slots and report timing, and no estimate is produced or written.
#include "firmware_app/service/pipeline.hpp"

namespace deckloc::app {

void run_visual_odometry_task(Pipeline& p);
void run_lidar_odometry_task(Pipeline& p);
void run_fusion_task(Pipeline& p);
void run_calibration_task(Pipeline& p);

}  // namespace deckloc::app
