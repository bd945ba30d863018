#pragma once
// The names of the KITTI odometry layout, shared by the reader and the writer so the two can
// never disagree.
namespace deckloc::sim::kitti_layout {

inline constexpr const char* kLeftFolder = "image_0";
inline constexpr const char* kRightFolder = "image_1";
inline constexpr const char* kLidarFolder = "velodyne";
inline constexpr const char* kImageExtension = ".png";
inline constexpr const char* kScanExtension = ".bin";
inline constexpr const char* kTimesName = "times.txt";

// deckloc's additions beside the KITTI layout; a plain KITTI sequence has none of them and is read
// without. Each is documented where it is read and written (kitti_scan_io, kitti_imu_io,
// kitti_text's TUM reader).
inline constexpr const char* kRingTimeFolder = "velodyne_ring_time";  // per-point ring and time
inline constexpr const char* kImuFile = "imu.csv";                    // the IMU stream
inline constexpr const char* kDeckGroundTruthFile = "groundtruth.tum";  // T_deck_body, TUM

}  // namespace deckloc::sim::kitti_layout
