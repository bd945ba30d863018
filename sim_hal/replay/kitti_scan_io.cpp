#include "sim_hal/replay/kitti_scan_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>

namespace deckloc::sim {

// The records are read and written as the host's floats: only valid on little-endian IEEE-754
// hosts, which covers both targets (x86-64 host, aarch64 flight computer).
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "KITTI .bin files are little-endian");
static_assert(std::numeric_limits<float>::is_iec559 && sizeof(float) == 4, "float32 required");

namespace {

constexpr std::size_t kFloatsPerPoint = 4;
constexpr std::size_t kBytesPerPoint = kFloatsPerPoint * sizeof(float);
// Points per fread/fwrite: a stack buffer of 16 KiB, so I/O needs no heap.
constexpr std::size_t kPointsPerChunk = 1024;
constexpr double kPi = 3.14159265358979323846;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

hal::LidarPoint point_from_record(const float* record, const SweepModel& sweep) {
  hal::LidarPoint p;
  p.x = record[0];
  p.y = record[1];
  p.z = record[2];
  p.intensity = record[3];
  p.time_offset_s = static_cast<float>(sweep_fraction_at_azimuth(p.x, p.y, sweep.direction) *
                                       sweep.sweep_duration_s);
  p.ring = hal::kRingUnknown;
  return p;
}

}  // namespace

double sweep_fraction_at_azimuth(float x, float y, SpinDirection direction) {
  const double azimuth = std::atan2(static_cast<double>(y), static_cast<double>(x));  // (-pi, pi]
  const double fraction = direction == SpinDirection::kClockwise ? (kPi - azimuth) / (2.0 * kPi)
                                                                 : (azimuth + kPi) / (2.0 * kPi);
  return std::fmin(1.0, std::fmax(0.0, fraction));
}

bool read_kitti_scan(const std::string& path, const SweepModel& sweep, hal::LidarScan& scan,
                     std::string& error) {
  scan.clear();
  std::error_code ec;
  const std::uintmax_t size_bytes = std::filesystem::file_size(path, ec);
  if (ec) {
    error = path + ": cannot read scan (" + ec.message() + ")";
    return false;
  }
  if (size_bytes % kBytesPerPoint != 0) {
    error = path + ": size " + std::to_string(size_bytes) +
            " bytes is not a multiple of 16 (float32 x, y, z, intensity); truncated?";
    return false;
  }
  const std::uintmax_t point_count = size_bytes / kBytesPerPoint;
  if (point_count > scan.capacity()) {
    error = path + ": " + std::to_string(point_count) + " points exceed the scan capacity of " +
            std::to_string(scan.capacity());
    return false;
  }
  const FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) {
    error = path + ": cannot open scan";
    return false;
  }
  float chunk[kPointsPerChunk * kFloatsPerPoint];
  std::uintmax_t remaining = point_count;
  while (remaining > 0) {
    const std::size_t want =
        static_cast<std::size_t>(std::min<std::uintmax_t>(remaining, kPointsPerChunk));
    if (std::fread(chunk, kBytesPerPoint, want, file.get()) != want) {
      scan.clear();
      error = path + ": read failed after " + std::to_string(point_count - remaining) + " of " +
              std::to_string(point_count) + " points";
      return false;
    }
    for (std::size_t i = 0; i < want; ++i) {
      scan.push_back(point_from_record(chunk + i * kFloatsPerPoint, sweep));
    }
    remaining -= want;
  }
  return true;
}

void write_kitti_scan(const std::string& path, const hal::LidarScan& scan) {
  FilePtr file(std::fopen(path.c_str(), "wb"));
  if (!file) throw std::runtime_error(path + ": cannot create scan file");
  float chunk[kPointsPerChunk * kFloatsPerPoint];
  std::size_t in_chunk = 0;
  auto flush = [&]() {
    if (std::fwrite(chunk, kBytesPerPoint, in_chunk, file.get()) != in_chunk) {
      throw std::runtime_error(path + ": write failed");
    }
    in_chunk = 0;
  };
  for (const hal::LidarPoint& p : scan) {
    float* record = chunk + in_chunk * kFloatsPerPoint;
    record[0] = p.x;
    record[1] = p.y;
    record[2] = p.z;
    record[3] = p.intensity;
    if (++in_chunk == kPointsPerChunk) flush();
  }
  flush();
  // fclose flushes the stdio buffer; a full disk shows up only here.
  if (std::fclose(file.release()) != 0) throw std::runtime_error(path + ": write failed on close");
}

namespace {

struct RingTimeRecord {
  float time_offset_s;
  std::uint16_t ring;
  std::uint16_t reserved;
};
static_assert(sizeof(RingTimeRecord) == 8, "ring/time sidecar records are 8 bytes");

}  // namespace

void write_ring_time_sidecar(const std::string& path, const hal::LidarScan& scan) {
  FilePtr file(std::fopen(path.c_str(), "wb"));
  if (!file) throw std::runtime_error(path + ": cannot create ring/time file");
  RingTimeRecord chunk[kPointsPerChunk];
  std::size_t in_chunk = 0;
  auto flush = [&]() {
    if (std::fwrite(chunk, sizeof(RingTimeRecord), in_chunk, file.get()) != in_chunk) {
      throw std::runtime_error(path + ": write failed");
    }
    in_chunk = 0;
  };
  for (const hal::LidarPoint& p : scan) {
    chunk[in_chunk] = {p.time_offset_s, p.ring, 0};
    if (++in_chunk == kPointsPerChunk) flush();
  }
  flush();
  if (std::fclose(file.release()) != 0) throw std::runtime_error(path + ": write failed on close");
}

bool read_ring_time_sidecar(const std::string& path, hal::LidarScan& scan, std::string& error) {
  std::error_code ec;
  const std::uintmax_t size_bytes = std::filesystem::file_size(path, ec);
  if (ec) {
    error = path + ": cannot read ring/time file (" + ec.message() + ")";
    return false;
  }
  if (size_bytes != scan.size() * sizeof(RingTimeRecord)) {
    error = path + ": " + std::to_string(size_bytes) + " bytes, but its scan has " +
            std::to_string(scan.size()) + " points (8 bytes each expected)";
    return false;
  }
  const FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) {
    error = path + ": cannot open ring/time file";
    return false;
  }
  RingTimeRecord chunk[kPointsPerChunk];
  std::size_t done = 0;
  while (done < scan.size()) {
    const std::size_t want = std::min(scan.size() - done, kPointsPerChunk);
    if (std::fread(chunk, sizeof(RingTimeRecord), want, file.get()) != want) {
      error = path + ": read failed after " + std::to_string(done) + " records";
      return false;
    }
    for (std::size_t i = 0; i < want; ++i) {
      hal::LidarPoint& p = scan[done + i];
      p.time_offset_s = chunk[i].time_offset_s;
      p.ring = chunk[i].ring;
    }
    done += want;
  }
  return true;
}

}  // namespace deckloc::sim
