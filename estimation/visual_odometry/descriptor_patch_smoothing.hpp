#pragma once
// The Gaussian smoothing rotated BRIEF compares (7x7, sigma 2, as cv::ORB), computed only on the
// 31x31 patch around one keypoint instead of over the whole level image.
//
// Why not cv::GaussianBlur: the descriptors of a 1080p pair read ~2 of the ~10 megapixels of
// their pyramids' smoothed levels, and smoothing whole bands of rows cost 7.0 ms of the pair's
// 19 ms of ORB extraction (measured, OpenCV 4.6, one thread); a call per patch costs ~7 us of
// set-up alone. The patch smoothing repeats OpenCV's arithmetic for an 8-bit image read through a
// submatrix (the separable float path: a row pass summing k[0..6] * pixel with fused
// multiply-adds, a column pass summing k[3] * centre + k[3+q] * (up + down), rounded to nearest
// even and saturated), so its output equals cv::GaussianBlur's bit for bit wherever OpenCV runs
// its AVX2/FMA code; a unit test checks it on simulated deck images. Where the CPU has no AVX2/FMA,
// `available()` is false and the extractor keeps cv::GaussianBlur.
#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

namespace deckloc::est::vo {

class DescriptorPatchSmoothing {
 public:
  static constexpr int kHalf = 15;                  // the patch's half side (31 px, ORB's)
  static constexpr int kKernelHalf = 3;             // 7x7 kernel
  static constexpr int kRows = 2 * kHalf + 1;       // 31 rows...
  static constexpr int kStep = 32;                  // ...of 31 used columns, padded to 32
  // A keypoint at least this far inside every border of its level image can be smoothed (the
  // padding column's taps reach one pixel further right than the patch's own).
  static constexpr int kMinBorder = kHalf + kKernelHalf + 1;

  DescriptorPatchSmoothing();
  // True where this CPU runs the vectorised code (AVX2 and FMA).
  static bool available();
  // Smooths the patch of `image` (CV_8UC1) centred at (cx, cy) into the kRows x kStep buffer;
  // centre() then points at (cx, cy)'s smoothed value, rows kStep apart. The patch and its kernel
  // reach (kHalf + kKernelHalf) px from the centre, which must lie inside the image.
  void smooth(const cv::Mat& image, int cx, int cy);
  const std::uint8_t* centre() const { return out_.data() + kHalf * kStep + kHalf; }

 private:
  std::array<float, 2 * kKernelHalf + 1> kernel_{};
  std::array<float, (kRows + 2 * kKernelHalf) * kStep> rows_{};  // row pass
  std::array<std::uint8_t, kRows * kStep> out_{};
};

}  // namespace deckloc::est::vo
