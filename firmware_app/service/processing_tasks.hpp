#pragma once
// The tasks downstream of acquisition. Each is a loop that waits on its wake-up, handles one
// input, records its run time, and reports that the input has left the pipeline.
//
// The estimators plug in here as their issues land. Lidar odometry (#4, lidar_odometry_task.cpp)
// publishes relative motions (scan-to-scan, scan-to-map) with covariance to fusion, T_deck_body
// to lo.tum and its health (ok / degenerate along a deck axis / lost) to health.csv; visual
// odometry (#5, visual_odometry_task.cpp) frame-to-frame motions, vo.tum and its health (ok /
// weak / lost). Calibration (#6) and fusion (#7) still only consume their inputs and report
// timing.
#include "firmware_app/service/pipeline.hpp"

namespace deckloc::app {

void run_visual_odometry_task(Pipeline& p);
void run_lidar_odometry_task(Pipeline& p);
void run_fusion_task(Pipeline& p);
void run_calibration_task(Pipeline& p);

}  // namespace deckloc::app
