#include "estimation/visual_odometry/orb_extractor.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/core/hal/hal.hpp>
#include <opencv2/imgproc.hpp>

namespace deckloc::est::vo {
namespace {

constexpr int kHalfPatch = 15;  // orientation disc radius (31 px patch)
static_assert(kHalfPatch == DescriptorPatchSmoothing::kHalf, "the smoothed patch must hold the BRIEF pattern");

// Intensity-centroid angle in degrees: atan2(m01, m10) over the disc (Rublee et al. 2011).
float ic_angle(const cv::Mat& image, const cv::Point2f& pt, const std::vector<int>& umax) {
  const int cx = cvRound(pt.x), cy = cvRound(pt.y);
  const int step = static_cast<int>(image.step1());
  const std::uint8_t* center = image.ptr<std::uint8_t>(cy) + cx;
  int m01 = 0, m10 = 0;
  for (int u = -kHalfPatch; u <= kHalfPatch; ++u) m10 += u * center[u];
  for (int v = 1; v <= kHalfPatch; ++v) {
    int v_sum = 0;
    const int d = umax[static_cast<std::size_t>(v)];
    for (int u = -d; u <= d; ++u) {
      const int val_plus = center[u + v * step], val_minus = center[u - v * step];
      v_sum += val_plus - val_minus;
      m10 += u * (val_plus + val_minus);
    }
    m01 += v * v_sum;
  }
  float angle = cv::fastAtan2(static_cast<float>(m01), static_cast<float>(m10));
  return angle;
}

}  // namespace

int descriptor_distance(const cv::Mat& a, int row_a, const cv::Mat& b, int row_b) {
  return cv::hal::normHamming(a.ptr<std::uint8_t>(row_a), b.ptr<std::uint8_t>(row_b), 32);
}

OrbExtractor::OrbExtractor(const OrbExtractorConfig& config) : config_(config) {
  // BRIEF test pairs: isotropic Gaussian, sigma = S / 5 for the S = 31 px patch, kept inside
  // the disc of radius 15 so that any rotation stays within the patch.
  std::mt19937_64 rng(config_.pattern_seed);
  std::normal_distribution<double> gauss(0.0, 31.0 / 5.0);
  while (pattern_.size() < 512) {
    const cv::Point p(static_cast<int>(std::lround(gauss(rng))), static_cast<int>(std::lround(gauss(rng))));
    if (p.x * p.x + p.y * p.y > kHalfPatch * kHalfPatch) continue;
    if (pattern_.size() % 2 == 1 && p == pattern_.back()) continue;  // a test needs two points
    pattern_.push_back(p);
  }
  // Budget per level proportional to 1/scale^level (ORB-SLAM2's split).
  const double f = 1.0 / config_.scale_factor;
  double per = config_.max_features * (1.0 - f) / (1.0 - std::pow(f, config_.levels));
  int used = 0;
  for (int l = 0; l + 1 < config_.levels; ++l) {
    const int n = static_cast<int>(std::lround(per));
    features_per_level_.push_back(n);
    used += n;
    per *= f;
  }
  features_per_level_.push_back(std::max(0, config_.max_features - used));
  // Row half-widths of the circular orientation patch.
  umax_.assign(kHalfPatch + 1, 0);
  for (int v = 0; v <= kHalfPatch; ++v)
    umax_[static_cast<std::size_t>(v)] =
        static_cast<int>(std::floor(std::sqrt(kHalfPatch * kHalfPatch - v * v + 0.5)));
}

void OrbExtractor::detect_level(const cv::Mat& image, int level, int budget,
                                std::vector<cv::KeyPoint>& out) {
  const int edge = config_.edge_px;
  const int w = image.cols - 2 * edge, h = image.rows - 2 * edge;
  if (w <= 0 || h <= 0 || budget <= 0) return;
  const int cell = config_.cell_px;
  const int nx = std::max(1, w / cell), ny = std::max(1, h / cell);
  const int per_cell = std::max(1, (budget + nx * ny - 1) / (nx * ny));
  const double cw = static_cast<double>(w) / nx, ch = static_cast<double>(h) / ny;
  // One FAST pass at the low threshold over the level (3 px of margin feed its circle). A
  // corner's score is the largest threshold at which it is still a corner, so "corners at the
  // high threshold" are those scoring at least it: a cell keeps those when it has any, else its
  // low-threshold corners, which is ORB-SLAM2's two-pass scheme without the second pass.
  constexpr int kFastBorder = 3;
  const cv::Rect roi(edge - kFastBorder, edge - kFastBorder, w + 2 * kFastBorder, h + 2 * kFastBorder);
  cell_kps_.clear();
  cv::FAST(image(roi), cell_kps_, config_.min_fast_threshold, true);
  const std::size_t cells = static_cast<std::size_t>(nx * ny);
  cell_of_.resize(cells);
  for (auto& c : cell_of_) c.clear();
  for (std::size_t i = 0; i < cell_kps_.size(); ++i) {
    cv::KeyPoint& k = cell_kps_[i];
    k.pt.x += static_cast<float>(roi.x);
    k.pt.y += static_cast<float>(roi.y);
    const int ix = static_cast<int>((k.pt.x - edge) / cw), iy = static_cast<int>((k.pt.y - edge) / ch);
    if (ix < 0 || iy < 0 || ix >= nx || iy >= ny) continue;  // in the FAST margin
    cell_of_[static_cast<std::size_t>(iy * nx + ix)].push_back(static_cast<int>(i));
  }
  level_kps_.clear();
  const float high = static_cast<float>(config_.fast_threshold);
  auto stronger = [&](int a, int b) {
    return cell_kps_[static_cast<std::size_t>(a)].response > cell_kps_[static_cast<std::size_t>(b)].response;
  };
  for (std::vector<int>& c : cell_of_) {
    if (c.empty()) continue;
    std::sort(c.begin(), c.end(), stronger);
    const bool has_high = cell_kps_[static_cast<std::size_t>(c.front())].response >= high;
    const std::size_t take = std::min(c.size(), static_cast<std::size_t>(per_cell));
    for (std::size_t j = 0; j < take; ++j) {
      const cv::KeyPoint& k = cell_kps_[static_cast<std::size_t>(c[j])];
      if (has_high && k.response < high) break;
      level_kps_.push_back(k);
    }
  }
  // Cells with few corners leave budget unused; cap at the level's budget by response.
  if (static_cast<int>(level_kps_.size()) > budget) {
    std::nth_element(level_kps_.begin(), level_kps_.begin() + budget, level_kps_.end(),
                     [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
    level_kps_.resize(static_cast<std::size_t>(budget));
  }
  const float scale = static_cast<float>(std::pow(config_.scale_factor, level));
  for (cv::KeyPoint& k : level_kps_) {
    k.angle = ic_angle(image, k.pt, umax_);
    k.octave = level;
    k.size = 31.0f * scale;
    k.pt *= scale;  // level-0 pixels
    out.push_back(k);
  }
}

void OrbExtractor::extract(const cv::Mat& gray, OrbFeatures& out) {
  CV_Assert(gray.type() == CV_8UC1);
  out.pyramid.resize(static_cast<std::size_t>(config_.levels));
  out.level_scale.resize(static_cast<std::size_t>(config_.levels));
  out.keypoints.clear();
  for (int l = 0; l < config_.levels; ++l) {
    const double s = std::pow(config_.scale_factor, l);
    out.level_scale[static_cast<std::size_t>(l)] = s;
    if (l == 0) {
      out.pyramid[0] = gray;
    } else {
      // The same level sizes cv::ORB uses internally, so octaves agree with its descriptors.
      const cv::Size size(cvRound(gray.cols / s), cvRound(gray.rows / s));
      cv::resize(out.pyramid[static_cast<std::size_t>(l - 1)], out.pyramid[static_cast<std::size_t>(l)],
                 size, 0, 0, cv::INTER_LINEAR);
    }
    detect_level(out.pyramid[static_cast<std::size_t>(l)], l,
                 features_per_level_[static_cast<std::size_t>(l)], out.keypoints);
  }
  // Rotated BRIEF on the smoothed levels (keypoints are grouped by level).
  out.descriptors.create(static_cast<int>(out.keypoints.size()), 32, CV_8UC1);
  if (config_.patch_smoothing && DescriptorPatchSmoothing::available() &&
      config_.edge_px >= DescriptorPatchSmoothing::kMinBorder) {
    describe_with_patches(out);
  } else {
    describe_with_bands(gray, out);
  }
}

void OrbExtractor::describe_with_patches(OrbFeatures& out) {
  steer_pattern(DescriptorPatchSmoothing::kStep);
  for (std::size_t i = 0; i < out.keypoints.size(); ++i) {
    const cv::KeyPoint& k = out.keypoints[i];
    const std::size_t l = static_cast<std::size_t>(k.octave);
    const float scale = static_cast<float>(out.level_scale[l]);
    patch_.smooth(out.pyramid[l], cvRound(k.pt.x / scale), cvRound(k.pt.y / scale));
    describe(patch_.centre(), k.angle, out.descriptors.ptr<std::uint8_t>(static_cast<int>(i)));
  }
}

void OrbExtractor::describe_with_bands(const cv::Mat& gray, OrbFeatures& out) {
  std::size_t first = 0;
  while (first < out.keypoints.size()) {
    const int level = out.keypoints[first].octave;
    const std::size_t l = static_cast<std::size_t>(level);
    const float scale = static_cast<float>(out.level_scale[l]);
    std::size_t last = first;
    float y_min = 1e9f, y_max = -1e9f;
    for (; last < out.keypoints.size() && out.keypoints[last].octave == level; ++last) {
      y_min = std::min(y_min, out.keypoints[last].pt.y / scale);
      y_max = std::max(y_max, out.keypoints[last].pt.y / scale);
    }
    // Smooth only the band of rows the level's patches touch (the sky above the horizon and
    // other empty bands cost nothing); pixels outside the band still feed the kernel.
    const cv::Mat& image = out.pyramid[l];
    // One level-0-sized buffer; each level uses its top-left corner, so the row step (and the
    // steered pattern's offsets) are the same on every level.
    blurred_.create(gray.size(), CV_8UC1);
    cv::Mat level_out = blurred_(cv::Rect(0, 0, image.cols, image.rows));
    const int r0 = std::max(0, cvRound(y_min) - kHalfPatch - 1);
    const int r1 = std::min(image.rows, cvRound(y_max) + kHalfPatch + 2);
    const cv::Rect band(0, r0, image.cols, r1 - r0);
    cv::Mat band_out = level_out(band);
    cv::GaussianBlur(image(band), band_out, cv::Size(7, 7), 2.0, 2.0, cv::BORDER_REFLECT_101);
    steer_pattern(static_cast<int>(blurred_.step1()));
    for (std::size_t i = first; i < last; ++i) {
      const cv::KeyPoint& k = out.keypoints[i];
      const std::uint8_t* centre = level_out.ptr<std::uint8_t>(cvRound(k.pt.y / scale)) + cvRound(k.pt.x / scale);
      describe(centre, k.angle, out.descriptors.ptr<std::uint8_t>(static_cast<int>(i)));
    }
    first = last;
  }
}

void OrbExtractor::describe(const std::uint8_t* centre, float angle_deg, std::uint8_t* out) const {
  const int bin = static_cast<int>(std::lround(angle_deg / (360.0f / kAngleBins))) % kAngleBins;
  const int* offset = steered_[static_cast<std::size_t>(bin)].data();
  for (int byte = 0; byte < 32; ++byte) {
    std::uint8_t v = 0;
    for (int bit = 0; bit < 8; ++bit, offset += 2)
      v = static_cast<std::uint8_t>(v | ((centre[offset[0]] < centre[offset[1]]) << bit));
    out[byte] = v;
  }
}

void OrbExtractor::steer_pattern(int step) {
  if (step == steered_step_) return;
  steered_step_ = step;
  steered_.assign(kAngleBins, std::vector<int>(pattern_.size()));
  for (int b = 0; b < kAngleBins; ++b) {
    const double angle = b * 2.0 * CV_PI / kAngleBins;
    const double c = std::cos(angle), s = std::sin(angle);
    for (std::size_t i = 0; i < pattern_.size(); ++i) {
      const cv::Point& p = pattern_[i];
      const int x = static_cast<int>(std::lround(p.x * c - p.y * s)), y = static_cast<int>(std::lround(p.x * s + p.y * c));
      steered_[static_cast<std::size_t>(b)][i] = y * step + x;
    }
  }
}

}  // namespace deckloc::est::vo
