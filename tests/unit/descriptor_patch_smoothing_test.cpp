// The ORB descriptors' patch smoothing must give cv::GaussianBlur's values bit for bit (the
// descriptors, and so every visual odometry result, are then the same as with whole-band
// smoothing). Checked on a simulated deck frame and on raw noise, whose every pixel value and
// rounding tie the kernel can meet. A different order of the sums changes a few values in a
// million (the column pairs summed outside in: 89 of the noise's 33 megapixels), hence so many.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "estimation/visual_odometry/descriptor_patch_smoothing.hpp"
#include "estimation/visual_odometry/orb_extractor.hpp"
#include "visual_odometry_rendered_deck.hpp"

namespace deckloc::est::vo {
namespace {

using P = DescriptorPatchSmoothing;

// How many patch pixels differ from GaussianBlur over a submatrix (the extractor's band mode:
// pixels outside the band feed the kernel), over patches tiling the image.
long mismatches(const cv::Mat& image) {
  constexpr int kSide = 2 * P::kHalf + 1;
  const cv::Rect band(0, 1, image.cols, image.rows - 2);
  cv::Mat reference(image.size(), CV_8UC1, cv::Scalar(0));
  cv::Mat band_out = reference(band);
  cv::GaussianBlur(image(band), band_out, cv::Size(7, 7), 2.0, 2.0, cv::BORDER_REFLECT_101);
  P patch;
  long wrong = 0;
  for (int cy = P::kMinBorder; cy + P::kMinBorder < image.rows; cy += kSide) {
    for (int cx = P::kMinBorder; cx + P::kMinBorder < image.cols; cx += kSide) {
      patch.smooth(image, cx, cy);
      for (int v = -P::kHalf; v <= P::kHalf; ++v)
        for (int u = -P::kHalf; u <= P::kHalf; ++u)
          wrong += patch.centre()[v * P::kStep + u] != reference.at<std::uint8_t>(cy + v, cx + u);
    }
  }
  return wrong;
}

TEST(DescriptorPatchSmoothing, EqualsGaussianBlurOnADeckFrame) {
  if (!P::available()) GTEST_SKIP() << "this CPU has no AVX2/FMA: the extractor smooths with cv::GaussianBlur";
  EXPECT_EQ(mismatches(test::deck_run().left[0]), 0);
}

TEST(DescriptorPatchSmoothing, EqualsGaussianBlurOnNoise) {
  if (!P::available()) GTEST_SKIP() << "this CPU has no AVX2/FMA: the extractor smooths with cv::GaussianBlur";
  cv::Mat noise(1080, 1920, CV_8UC1);
  cv::RNG rng(7);
  long wrong = 0;
  for (int k = 0; k < 16; ++k) {
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    wrong += mismatches(noise);
  }
  EXPECT_EQ(wrong, 0);
}

TEST(DescriptorPatchSmoothing, RefusesAPatchReachingPastTheBorder) {
  if (!P::available()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  const cv::Mat image(100, 100, CV_8UC1, cv::Scalar(128));
  P patch;
  EXPECT_NO_THROW(patch.smooth(image, P::kMinBorder, P::kMinBorder));
  EXPECT_NO_THROW(patch.smooth(image, 99 - P::kMinBorder, 99 - P::kMinBorder));
  EXPECT_THROW(patch.smooth(image, P::kMinBorder - 2, 50), cv::Exception);
  EXPECT_THROW(patch.smooth(image, 100 - P::kMinBorder, 50), cv::Exception);
  EXPECT_THROW(patch.smooth(image, 50, 100 - P::kMinBorder + 2), cv::Exception);
}

// The extractor's two smoothing paths give the same keypoints and descriptors.
TEST(DescriptorPatchSmoothing, ExtractorDescriptorsEqualThoseOnSmoothedBands) {
  if (!P::available()) GTEST_SKIP() << "this CPU has no AVX2/FMA: only the band path runs";
  OrbExtractorConfig bands_config;
  bands_config.patch_smoothing = false;
  OrbExtractor patches, bands(bands_config);
  for (int k : {0, 6, 11}) {
    const cv::Mat& image = test::deck_run().left[static_cast<std::size_t>(k)];
    OrbFeatures a, b;
    patches.extract(image, a);
    bands.extract(image, b);
    ASSERT_GT(a.keypoints.size(), 200u);
    ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
    EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_HAMMING), 0.0) << "frame " << k;
  }
}

}  // namespace
}  // namespace deckloc::est::vo
