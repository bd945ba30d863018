#pragma once
// ORB features (FAST corners + rotated BRIEF, paper §3.1.1) spread evenly over the image.
// On every pyramid level each grid cell keeps its strongest FAST corners at a high threshold, or
// at a low one where it has none at the high one (ORB-SLAM2's scheme), so
// a bright textured patch cannot take the whole budget from the rest of the image. Orientation is
// the intensity centroid (Rublee et al. 2011). Descriptors are rotated (steered) BRIEF: 256
// intensity comparisons on the Gaussian-smoothed level image (7x7, sigma 2, as cv::ORB), at point
// pairs rotated by the keypoint's angle. The pairs are drawn once, at construction, from BRIEF's
// isotropic Gaussian (Calonder et al. 2010, G II) with a fixed seed, inside the 15 px disc.
// Corners (cv::FAST) and pyramid (cv::resize) are OpenCV's; the smoothing is cv::GaussianBlur's,
// computed per keypoint patch where the CPU allows (descriptor_patch_smoothing.hpp says why);
// cv::ORB::compute itself is not used on the hot path because it rebuilds, pads and smooths its
// own pyramid, ~4.6 ms per 1080p image before the first descriptor (measured, OpenCV 4.6).
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "estimation/visual_odometry/descriptor_patch_smoothing.hpp"

namespace deckloc::est::vo {

struct OrbExtractorConfig {
  int max_features = 1500;        // per image, over all levels (ORB-SLAM2 stereo: 1200 at KITTI)
  int levels = 4;                 // pyramid levels; taxiing changes scale slowly
  double scale_factor = 1.2;      // between levels (ORB default)
  int cell_px = 40;               // grid cell side on each level, pixels of that level
  int fast_threshold = 20;        // FAST intensity threshold tried first
  int min_fast_threshold = 9;     // fallback for cells with no corner at the first threshold
                                  // (ORB-SLAM2: 7; 9 costs ~10 % less FAST time at 1080p with
                                  // the same nominal-run accuracy, measured)
  int edge_px = 19;               // no keypoint closer to a level's border (15 px patch + blur)
  std::uint64_t pattern_seed = 0x0DB1EF;  // the BRIEF test pattern (fixed: descriptors must agree)
  // Smooth per keypoint patch where the CPU allows (the same values, 5 ms less per 1080p pair);
  // false smooths bands of rows with cv::GaussianBlur, as on CPUs without AVX2/FMA.
  bool patch_smoothing = true;
};

// Keypoints (pt in level-0 pixels, octave = level) and their 32-byte descriptors, plus the
// unblurred pyramid for the stereo matcher's sub-pixel refinement.
struct OrbFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;               // rows match keypoints, CV_8UC1 x 32
  std::vector<cv::Mat> pyramid;      // level images (unsmoothed)
  std::vector<double> level_scale;   // scale_factor^level
};

class OrbExtractor {
 public:
  explicit OrbExtractor(const OrbExtractorConfig& config = {});
  // Fills `out` (its buffers are reused between calls).
  void extract(const cv::Mat& gray, OrbFeatures& out);
  const OrbExtractorConfig& config() const { return config_; }

 private:
  void detect_level(const cv::Mat& image, int level, int budget, std::vector<cv::KeyPoint>& out);
  // The 256 comparisons around `centre` (a smoothed pixel; rows steered_step_ apart).
  void describe(const std::uint8_t* centre, float angle_deg, std::uint8_t* out) const;
  void describe_with_patches(OrbFeatures& out);
  void describe_with_bands(const cv::Mat& gray, OrbFeatures& out);
  void steer_pattern(int step);

  OrbExtractorConfig config_;
  std::vector<cv::Point> pattern_;  // 2 x 256 sample offsets
  static constexpr int kAngleBins = 30;  // 12-degree steps, as cv::ORB's lookup
  std::vector<std::vector<int>> steered_;  // per angle bin: 512 offsets into the level image
  int steered_step_ = -1;                  // the row step they were computed for
  cv::Mat blurred_;                        // smoothed bands (where patches are not used)
  DescriptorPatchSmoothing patch_;
  std::vector<int> features_per_level_;
  std::vector<int> umax_;  // half-width of the orientation disc per row
  std::vector<cv::KeyPoint> cell_kps_, level_kps_;
  std::vector<std::vector<int>> cell_of_;  // corners per grid cell
};

// Hamming distance of two 32-byte descriptors.
int descriptor_distance(const cv::Mat& a, int row_a, const cv::Mat& b, int row_b);

}  // namespace deckloc::est::vo
