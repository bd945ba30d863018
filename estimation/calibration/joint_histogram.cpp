#include "estimation/calibration/joint_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace deckloc::est::calib {
namespace {

// Position of v01 on the bin-centre axis: centre of bin i at (i + 0.5) / bins.
void split_between_centres(double v01, int bins, int& lower, double& upper_weight) {
  const double pos = std::clamp(v01, 0.0, 1.0) * bins - 0.5;
  const double clamped = std::clamp(pos, 0.0, static_cast<double>(bins - 1));
  lower = std::min(static_cast<int>(clamped), bins - 2);
  upper_weight = clamped - lower;
}

// -sum p lg p over the entries (eqs. 4-6), with p = c / total.
double entropy(const std::vector<double>& counts, double total) {
  double h = 0.0;
  for (double c : counts) {
    if (c <= 0.0) continue;
    const double p = c / total;
    h -= p * std::log(p);
  }
  return h;
}

std::vector<double> gaussian_kernel(double sigma) {
  const int half = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<double> k(static_cast<std::size_t>(2 * half + 1));
  for (int i = -half; i <= half; ++i) {
    k[static_cast<std::size_t>(i + half)] = std::exp(-0.5 * i * i / (sigma * sigma));
  }
  return k;
}

}  // namespace

JointHistogram::JointHistogram(int intensity_bins, int gray_bins)
    : nx_(intensity_bins), ny_(gray_bins) {
  if (nx_ < 2 || ny_ < 2) throw std::invalid_argument("JointHistogram: at least 2 bins per axis");
  counts_.assign(static_cast<std::size_t>(nx_ * ny_), 0.0);
  scratch_.assign(counts_.size(), 0.0);
}

void JointHistogram::add(double x01, double y01) {
  int ix = 0, iy = 0;
  double wx = 0.0, wy = 0.0;
  split_between_centres(x01, nx_, ix, wx);
  split_between_centres(y01, ny_, iy, wy);
  at(ix, iy) += (1.0 - wx) * (1.0 - wy);
  at(ix + 1, iy) += wx * (1.0 - wy);
  at(ix, iy + 1) += (1.0 - wx) * wy;
  at(ix + 1, iy + 1) += wx * wy;
  total_ += 1.0;
}

void JointHistogram::clear() {
  std::fill(counts_.begin(), counts_.end(), 0.0);
  total_ = 0.0;
}

// Separable: along the gray axis into scratch_, then along the intensity axis back. Mass that the
// kernel would push past the ends is kept by renormalising the kernel per bin, so the total (the
// sample count) is unchanged.
void JointHistogram::smooth(double sigma_bins) {
  if (sigma_bins <= 0.0) return;
  const std::vector<double> k = gaussian_kernel(sigma_bins);
  const int half = static_cast<int>(k.size() / 2);
  auto convolve = [&](const std::vector<double>& in, std::vector<double>& out, bool along_gray) {
    const int n_along = along_gray ? ny_ : nx_;
    for (int ix = 0; ix < nx_; ++ix) {
      for (int iy = 0; iy < ny_; ++iy) {
        const int centre = along_gray ? iy : ix;
        double sum = 0.0, norm = 0.0;
        for (int d = -half; d <= half; ++d) {
          const int j = centre + d;
          if (j < 0 || j >= n_along) continue;
          const double w = k[static_cast<std::size_t>(d + half)];
          sum += w * in[static_cast<std::size_t>(along_gray ? ix * ny_ + j : j * ny_ + iy)];
          norm += w;
        }
        out[static_cast<std::size_t>(ix * ny_ + iy)] = sum / norm;
      }
    }
  };
  convolve(counts_, scratch_, true);
  convolve(scratch_, counts_, false);
  // The per-bin renormalisation keeps the mass only approximately; restore the exact total.
  double mass = 0.0;
  for (double c : counts_) mass += c;
  if (mass > 0.0) {
    for (double& c : counts_) c *= total_ / mass;
  }
}

double JointHistogram::mutual_information() const {
  if (total_ <= 0.0) return 0.0;
  std::vector<double> px(static_cast<std::size_t>(nx_), 0.0), py(static_cast<std::size_t>(ny_), 0.0);
  for (int ix = 0; ix < nx_; ++ix) {
    for (int iy = 0; iy < ny_; ++iy) {
      const double c = count(ix, iy);
      px[static_cast<std::size_t>(ix)] += c;
      py[static_cast<std::size_t>(iy)] += c;
    }
  }
  return entropy(px, total_) + entropy(py, total_) - entropy(counts_, total_);  // eq. 3
}

}  // namespace deckloc::est::calib
