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

}  // namespace deckloc::sim::kitti_layout
