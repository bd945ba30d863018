#pragma once
// The IMU stream beside a KITTI-layout sequence (the odometry layout has none): imu.csv, one
// sample per line after the header `t_s,fx,fy,fz,wx,wy,wz` - time in seconds (9 decimals),
// specific force (m/s^2) and angular rate (rad/s) in the IMU frame, each with 17 significant
// digits so a replay reads back exactly what was recorded.
#include <string>
#include <vector>

#include "hal/messages.hpp"

namespace deckloc::sim {

inline constexpr const char* kImuCsvHeader = "t_s,fx,fy,fz,wx,wy,wz";

std::string imu_csv_line(const hal::ImuSample& sample);  // with the trailing newline

// Reads the whole file. Throws std::runtime_error naming file:line for a wrong header, a line
// without 7 finite numbers, or a time not after the previous one.
std::vector<hal::ImuSample> read_imu_csv(const std::string& path);

}  // namespace deckloc::sim
