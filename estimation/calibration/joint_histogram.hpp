#pragma once
// The joint histogram of lidar intensity X and image gray level Y over the projected points, and
// the mutual information of eqs. 3-6 computed from it.
//
// Binning: each sample spreads its unit weight over the 2x2 nearest bin centres, bilinearly (a
// triangular Parzen window one bin wide). A sample whose gray or intensity changes slightly then
// changes the histogram slightly, so MI varies continuously with the extrinsic instead of jumping
// when a sample crosses a bin edge. smooth() then applies a Gaussian kernel (a wider Parzen
// window) to the joint histogram; the marginals are taken from the smoothed joint, so p_X, p_Y
// and p_XY stay consistent and MI >= 0.
#include <vector>

namespace deckloc::est::calib {

class JointHistogram {
 public:
  JointHistogram(int intensity_bins, int gray_bins);

  // x01, y01 in [0, 1]: the intensity and the gray level scaled to the unit interval.
  void add(double x01, double y01);
  void clear();
  // Gaussian kernel of `sigma_bins` on the joint histogram, truncated at 3 sigma; no-op at 0.
  void smooth(double sigma_bins);

  double samples() const { return total_; }
  // MI(X, Y) = H(X) + H(Y) - H(X, Y) (eq. 3) with the entropies of eqs. 4-6, natural logarithm
  // (the paper's lg scales all three terms alike and does not move the maximum). 0 when empty.
  double mutual_information() const;

  int intensity_bins() const { return nx_; }
  int gray_bins() const { return ny_; }
  double count(int ix, int iy) const { return counts_[static_cast<std::size_t>(ix * ny_ + iy)]; }

 private:
  double& at(int ix, int iy) { return counts_[static_cast<std::size_t>(ix * ny_ + iy)]; }

  int nx_, ny_;
  std::vector<double> counts_;   // nx_ x ny_, row = intensity bin
  std::vector<double> scratch_;  // for the separable smoothing
  double total_ = 0.0;
};

}  // namespace deckloc::est::calib
