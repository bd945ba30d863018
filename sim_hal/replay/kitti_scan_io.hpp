#pragma once
// KITTI velodyne scans: a .bin file of float32 (x, y, z, intensity) records, little-endian, one
// per point, in the lidar frame. The format carries neither per-point time nor ring, so reading
// reconstructs each point's time from its azimuth and marks the ring unknown.
#include <string>

#include "hal/messages.hpp"

namespace deckloc::sim {

// Rotation of a spinning lidar seen from above (from +z looking down).
enum class SpinDirection {
  kClockwise,         // azimuth atan2(y, x) decreases with time: rear, left, front, right, rear
  kCounterClockwise,  // azimuth increases with time: rear, right, front, left, rear
};

// How a sweep maps azimuth to time: the sweep starts and ends pointing backwards (azimuth +-pi)
// and covers 360 degrees in sweep_duration_s, so the lidar faces forward at mid-sweep.
struct SweepModel {
  double sweep_duration_s = 0.1;                        // 10 Hz, KITTI's HDL-64E rate
  SpinDirection direction = SpinDirection::kClockwise;  // Velodyne HDL-64E: clockwise
};

// Fraction of the sweep in [0, 1] at which the beam points at the azimuth of (x, y).
double sweep_fraction_at_azimuth(float x, float y, SpinDirection direction);

// Reads one scan into `scan` (points only; the caller sets stamp, seq and sweep_duration). Never
// allocates: `scan` must have been reserve()d. On failure returns false with `error` naming the
// file: unreadable, size not a multiple of 16 bytes, or more points than scan.capacity(). The
// scan is left empty then.
bool read_kitti_scan(const std::string& path, const SweepModel& sweep, hal::LidarScan& scan,
                     std::string& error);

// Writes the scan's points as x, y, z, intensity (time offsets and rings are not part of the
// format). Throws std::runtime_error naming the file on failure.
void write_kitti_scan(const std::string& path, const hal::LidarScan& scan);

// What the .bin format drops, kept beside it by deckloc's recordings so a replay sees the scan
// exactly as recorded: velodyne_ring_time/NNNNNN.bin holds one 8-byte record per point of the
// .bin of the same name, in its order: float32 time offset in the sweep (s), uint16 ring
// (0xFFFF unknown), uint16 zero; little-endian.
void write_ring_time_sidecar(const std::string& path, const hal::LidarScan& scan);
// Replaces the time offsets and rings of the points already in `scan` (read from the .bin) by
// the sidecar's. False with `error` naming the file when it is unreadable or its record count
// differs from the scan's point count.
bool read_ring_time_sidecar(const std::string& path, hal::LidarScan& scan, std::string& error);

}  // namespace deckloc::sim
