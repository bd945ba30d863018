#pragma once
// Every tunable of the mutual-information (MI) extrinsic calibration (paper §2.2, eqs. 2-7), with
// the default used when a caller leaves it alone. The search runs coarse to fine over `levels`:
// each level blurs the image, sets the histogram resolution and the pattern-search steps.
#include <limits>
#include <vector>

namespace deckloc::est::calib {

// The joint histogram of (lidar intensity, image gray) that eqs. 4-6 take their probabilities from.
struct HistogramConfig {
  int intensity_bins = 32;  // X: lidar intensity 0..1
  int gray_bins = 32;       // Y: image gray 0..255
  // Gaussian kernel on the joint histogram, in bins (0 = none). With a few hundred points per
  // frame a 32x32 histogram is sparse; the kernel is a Parzen-window estimate of the density, so
  // the entropies are not dominated by which single bin a sample happened to fall in.
  double smoothing_sigma_bins = 1.0;
  // Lidar intensity falls off with range, so a sweep rarely spans 0..1. Stretching the observed
  // [min, max] of the points (fixed per calibration, independent of the extrinsic) over the bins
  // uses the histogram's resolution; it does not change which extrinsic maximises MI.
  bool stretch_intensity_range = true;
};

// One level of the coarse-to-fine search.
struct SearchLevel {
  double image_blur_sigma_px = 0.0;  // Gaussian blur of the image first (0 = none): widens the basin
  HistogramConfig histogram;
  double initial_translation_step_m = 0.04;
  double initial_rotation_step_rad = 0.01;
  // The level ends when both steps have shrunk below these (or after max_iterations).
  double final_translation_step_m = 0.002;
  double final_rotation_step_rad = 0.0002;
};

struct PatternSearchConfig {
  double step_shrink = 0.5;   // steps are multiplied by this when no neighbour improves MI
  int max_iterations = 200;   // per level: one iteration = one poll of the 12 neighbours
  // A neighbour must beat the current MI by this much to be taken: stops the search from
  // wandering over ties on a flat plateau.
  double min_improvement = 1e-9;
};

// Defaults chosen by measurement: see default_search_levels() in mutual_information_calibration.cpp.
std::vector<SearchLevel> default_search_levels();

struct MutualInformationConfig {
  // Fewer projected points than this (summed over all frames) and the estimate is refused: MI
  // from a handful of samples is noise.
  int min_projected_points = 150;
  // Points nearer than this to the camera are not used (the airframe, and points whose pixel moves
  // by many pixels for a millimetre of extrinsic).
  double min_depth_m = 0.5;
  // Points farther than this from the lidar are not used (infinity = all). On the simulated deck,
  // far returns (the island at ~115 m) carry an intensity set by incidence and range fall-off
  // rather than by albedo, and MI rose by moving them onto the uniform sky. `deckloc calibrate`
  // sets 40 m (calibration.max_range_m): with it (and its wider capture level) one of three starts
  // 10 cm / 3 degrees off reached 0.09 degrees, the other two still ended 1.4-2.7 degrees off
  // (tests/scenario/calibrate_check.cpp).
  double max_range_m = std::numeric_limits<double>::infinity();
  // The search refines a current estimate: it stays within this box around the initial guess
  // (per axis). With a few hundred points, MI far from the truth has spurious maxima higher than
  // the true one (points of one object moved onto a uniform region, e.g. the sky); unbounded, the
  // search walked metres away on the deck simulator. A 5 cm / 2 degree mount knock and a 10 cm /
  // 3 degree start error fit inside.
  double max_translation_offset_m = 0.20;
  double max_rotation_offset_rad = 0.105;  // 6 degrees
  PatternSearchConfig search;
  std::vector<SearchLevel> levels = default_search_levels();
};

}  // namespace deckloc::est::calib
