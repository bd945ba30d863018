#include "estimation/visual_odometry/descriptor_patch_smoothing.hpp"

#include <immintrin.h>

#include <opencv2/imgproc.hpp>

namespace deckloc::est::vo {
namespace {

constexpr int kTaps = 2 * DescriptorPatchSmoothing::kKernelHalf + 1;
constexpr int kPassRows = DescriptorPatchSmoothing::kRows + 2 * DescriptorPatchSmoothing::kKernelHalf;
constexpr int kBlocks = DescriptorPatchSmoothing::kStep / 8;  // 8 floats per AVX register
constexpr double kSigma = 2.0;                                 // cv::ORB's descriptor smoothing

// Eight pixels from p as floats.
__attribute__((target("avx2,fma"))) inline __m256 load8(const std::uint8_t* p) {
  return _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}

__attribute__((target("avx2,fma"))) void smooth_avx2(const cv::Mat& image, int cx, int cy, const float* k,
                                                     float* rows, std::uint8_t* out) {
  constexpr int H = DescriptorPatchSmoothing::kHalf, R = DescriptorPatchSmoothing::kKernelHalf;
  constexpr int S = DescriptorPatchSmoothing::kStep;
  // Row pass over the patch's rows and the kernel's rows above and below it: output column c is
  // image column cx - H + c; each starts at k[0] * pixel and adds the other taps left to right.
  for (int r = 0; r < kPassRows; ++r) {
    const std::uint8_t* src = image.ptr<std::uint8_t>(cy - H - R + r) + (cx - H - R);
    for (int b = 0; b < kBlocks; ++b) {
      __m256 acc = _mm256_mul_ps(load8(src + 8 * b), _mm256_set1_ps(k[0]));
      for (int i = 1; i < kTaps; ++i) acc = _mm256_fmadd_ps(load8(src + 8 * b + i), _mm256_set1_ps(k[i]), acc);
      _mm256_storeu_ps(rows + r * S + 8 * b, acc);
    }
  }
  // Column pass of the symmetric kernel: centre first, then each pair of rows R - q and R + q.
  for (int r = 0; r < DescriptorPatchSmoothing::kRows; ++r) {
    const float* centre = rows + (r + R) * S;
    for (int b = 0; b < kBlocks; ++b) {
      __m256 acc = _mm256_mul_ps(_mm256_loadu_ps(centre + 8 * b), _mm256_set1_ps(k[R]));
      for (int q = 1; q <= R; ++q) {
        const __m256 pair = _mm256_add_ps(_mm256_loadu_ps(centre + q * S + 8 * b), _mm256_loadu_ps(centre - q * S + 8 * b));
        acc = _mm256_fmadd_ps(pair, _mm256_set1_ps(k[R + q]), acc);
      }
      const __m256i v = _mm256_cvtps_epi32(acc);  // nearest, ties to even (the default mode)
      const __m128i v16 = _mm_packs_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(out + r * S + 8 * b), _mm_packus_epi16(v16, v16));
    }
  }
}

}  // namespace

DescriptorPatchSmoothing::DescriptorPatchSmoothing() {
  const cv::Mat k = cv::getGaussianKernel(kTaps, kSigma, CV_32F);  // the kernel GaussianBlur uses
  for (int i = 0; i < kTaps; ++i) kernel_[static_cast<std::size_t>(i)] = k.at<float>(i);
}

bool DescriptorPatchSmoothing::available() {
  static const bool cpu_has_it = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return cpu_has_it;
}

void DescriptorPatchSmoothing::smooth(const cv::Mat& image, int cx, int cy) {
  CV_Assert(image.type() == CV_8UC1 && available());
  // Columns cx - 18 .. cx + 19 (the padding column's taps) and rows cy - 18 .. cy + 18 are read.
  CV_Assert(cx - kHalf - kKernelHalf >= 0 && cx - kHalf - kKernelHalf + kStep + 2 * kKernelHalf <= image.cols);
  CV_Assert(cy - kHalf - kKernelHalf >= 0 && cy + kHalf + kKernelHalf < image.rows);
  smooth_avx2(image, cx, cy, kernel_.data(), rows_.data(), out_.data());
}

}  // namespace deckloc::est::vo
