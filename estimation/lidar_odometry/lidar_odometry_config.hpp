#pragma once
// Every tunable of the lidar odometry, with the default used when a config omits it. The service's
// `lidar_odometry:` config section maps onto these one to one (config/base.yaml documents them).
#include <cstddef>

#include "estimation/lidar_odometry/inertial_prediction.hpp"

namespace deckloc::est::lo {

// Ring recovery from elevation angles (scans without a ring field, e.g. KITTI .bin).
struct RingRecoveryConfig {
  int beams = 0;                        // expected beam count; 0 = unknown, take what the data shows
  // Two elevations closer than this belong to the same beam. Beams of a 64-beam HDL-64 are
  // ~0.33 degrees apart, a 32-beam sensor's ~1 degree; the per-beam spread is ~0.05 degrees.
  double max_gap_within_beam_deg = 0.15;
  double histogram_bin_deg = 0.02;      // resolution of the elevation histogram
};

// Feature extraction per ring by the smoothness c of eq. 13.
struct FeatureConfig {
  // |S| = 2 * half_window neighbours of point i on its ring. LOAM's 5 suits 0.2-degree lidars; at
  // 1 degree a 10 m wide surface 80 m away spans 7 columns, so a narrower window keeps it.
  int half_window = 3;
  double edge_threshold = 0.015;     // c above this: edge candidate (a 90-degree corner gives ~0.025)
  double planar_threshold = 0.005;   // c below this: planar candidate (a flat ring arc gives ~0.001)
  int sectors = 6;                   // each ring split into this many azimuth sectors
  int edges_per_sector = 4;          // strongest edges kept per sector (E_k)
  int planes_per_sector = 8;         // flattest planar points kept per sector (H_k)
  // Guards. Occlusion: consecutive returns whose ranges differ by more than this fraction of the
  // nearer range; the far side's neighbours are not used (they may lie on a shadow boundary).
  double occlusion_range_ratio = 0.1;
  // Near-parallel surface: a point whose spacing to both neighbours exceeds this multiple of the
  // spacing a surface facing the beam would give (1 / cos(incidence); 2 = 60 degrees). Beyond
  // ~65 degrees the uneven spacing alone lifts c of a flat wall above edge_threshold.
  double parallel_spacing_factor = 2.0;
  // A window spanning a gap in azimuth (missing returns) wider than this many steps is not used.
  double max_azimuth_gap_steps = 2.5;
  double min_range_m = 1.0;          // closer returns (the airframe itself) are ignored
  double max_range_m = 100.0;        // farther returns are too sparse for a local fit
  // Paint points (deck markings): a flat return (c below paint_max_smoothness) whose intensity is
  // at least paint_contrast times the median of the paint_half_window returns either side of it,
  // and at least paint_min_step above it (so two quantisation levels over a dark background are
  // not paint). White deck paint reflects ~6x the non-skid around it; the non-skid's own wear
  // pattern varies by ~35 % (the simulator's textured reflectivity). 0 switches paint off.
  double paint_contrast = 2.5;
  double paint_min_step = 0.012;     // intensity units (0..1); 8-bit sensors: 3 levels
  double paint_max_smoothness = 0.01;
  // The background window: wider than a stripe's crossing (a 0.45 m line spans 1-2 columns at
  // 15 m), narrow enough to stay on the deck.
  int paint_half_window = 5;
};

// Correspondences and residuals (eqs. 14 and 15).
struct MatchConfig {
  // Scan-to-scan (paper's j, l, m): j and l within this of the moved source point...
  double scan_max_distance_m = 2.0;
  // ...and m, on the neighbouring ring, within this (deck rings lie metres apart far out).
  double scan_adjacent_ring_distance_m = 8.0;
  int scan_ring_reach = 2;            // l or m is searched on rings ring(j) +- 1 .. this
  // The triangle j, l, m must not be thin: sin of its angle at j at least this.
  double min_triangle_sine = 0.17;
  // Scan-to-map: least-squares line or plane over the nearest map points.
  int neighbours = 5;                 // nearest neighbours for a line or plane fit
  double max_neighbour_distance_m = 2.0;  // the farthest of them must be within this
  // A line fit is accepted when its largest eigenvalue exceeds this multiple of the second.
  double line_eigen_ratio = 3.0;
  // A plane fit is accepted when all neighbours lie within this distance of the plane, and the
  // neighbours are not collinear (second eigenvalue of their scatter above this, m^2).
  double plane_max_deviation_m = 0.03;
  double plane_min_spread_m2 = 0.01;
  double huber_loss_m = 0.05;         // robust loss scale (Huber) on each residual
  // Weight of a point-to-line residual relative to a point-to-plane one. A 1-degree lidar samples
  // a corner up to one column spacing (r * 0.017) away from the true edge, differently from sweep
  // to sweep, so edge residuals carry a bias of centimetres that planar ones do not.
  double edge_weight = 1.0;
  // Weight of a paint point's point-to-line residual. A paint point is the centre of a ring's
  // crossing of a stripe (0.3-1 m wide), a column spacing or so off the stripe's centre line, so
  // its residual spreads more than an edge's; the Huber loss already caps what a far one pulls.
  // Measured on the nominal run (with the tracked motion prior): 1.0 gives 0.04 m ATE over the
  // first 20 s, 0.3 gives 0.07 m and leaves a painted floor without other structure degenerate
  // along the deck (the unit test of a painted floor). Lidar alone on nominal, seeds 1-12, first
  // 60 s, ATE / the largest translation error within 10 s (with map_source_edge_voxel_m 0.7):
  // 2.0 gives 0.073 / 0.095 m, 1.0 0.096 / 0.100; 3.0 (with 0.1 m edges) 0.050 / 0.087 against
  // 2.0's 0.057 / 0.088, but whole nominal runs (seeds 1-6, 0.2 m edges) 0.65 m on average
  // against 0.55.
  double paint_weight = 2.0;
  // Paint lines in the map are fitted through this many nearest paint points within this reach:
  // one keyframe holds one point per ring crossing of a stripe, and deck rings lie 1-4 m apart
  // within 30 m of a 3 m high lidar (closer where keyframes overlap).
  int paint_neighbours = 3;
  double paint_max_neighbour_distance_m = 4.0;
  int max_iterations = 10;            // Ceres iterations per solve
  int outer_iterations = 3;           // re-associations per solve
  std::size_t min_correspondences = 30;  // fewer: the solve is refused (lost)
  // Motion prior: a pull toward the constant-velocity prediction (eq. 16's initial guess) as firm
  // as the prediction is known. The odometry tracks the covariance of its per-sweep motion; each
  // sweep it grows by this much change of the motion between two sweeps (1 sigma; 0.01 m per
  // 0.1 s sweep is 1 m/s^2, a hard brake for a taxiing aircraft; 0.01 rad is 1 rad/s^2), and the
  // scene's information shrinks it. A direction the scene barely constrains then keeps its
  // velocity instead of random-walking; one it constrains follows the scene. (A fixed prior of
  // 0.05 m / 0.005 rad held a wrong velocity too firmly, 0.5 m / 0.05 rad let degenerate
  // directions wander: 10 m and 2.4 m ATE on the nominal run without paint.) The degeneracy
  // analysis looks at the scene's information only, without this prior.
  double motion_change_translation_m = 0.01;
  double motion_change_rotation_rad = 0.01;
  double residual_sigma_m = 0.03;       // typical point-to-plane residual of an inlier (prior units)
};

// Degeneracy (Zhang and Singh 2016) on the eigenvalues of the normal matrix J^T J.
struct DegeneracyConfig {
  // Rotation is weighed as a displacement at this lever arm so that one threshold serves all six
  // directions (information in m^-2 per residual, unit weights).
  double rotation_lever_m = 10.0;
  // A direction whose eigenvalue is below this is degenerate: it is kept at the prediction
  // (solution remapping) and its variance is inflated. ~ the number of perfectly aligned
  // constraints needed along one direction.
  double min_eigenvalue = 2.0;
  // A solve with a motion prior is remapped only when some direction is below this
  // (<= min_eigenvalue); otherwise the solve's weighing of the scene's weak pull against the
  // prediction stands along its degenerate directions. Measured, lidar alone: nominal's weakest
  // deck (66-93 s, 0.47-2.0 scan-to-map) holds far better weighed (0.1 here: whole runs of seeds
  // 1-10 0.45 m ATE on average, 1.15 m remapped; seed 3 0.39 against 4.53 m; lidar_degenerate
  // 1.01 against 0.99 m), yet fused it was worse where the lidar carries alone (full size:
  // camera_freeze 0.044 / 0.100 m against 0.035 / 0.091, visual_degraded 0.042 / 0.104 against
  // 0.034 / 0.105); and the weak pull is also the nearest-neighbour association's toward the
  // target's own pattern: in a corridor with two kerbs by its walls (0.3-2.0) the rig lagged
  // 2.2 m behind a perfect IMU in 3 s, weighed, against 0.06 m remapped. Until the two can be
  // told apart, every degenerate direction is remapped.
  double unobserved_eigenvalue = 2.0;
  // Variance given to a degenerate direction, in the scaled coordinates (m^2; rotation as m^2 of
  // arc at rotation_lever_m).
  double degenerate_variance = 1.0e4;
  // Health hysteresis: once degenerate, the published state returns to ok only after this many
  // consecutive sweeps whose weakest eigenvalue exceeds recover_factor x min_eigenvalue, so a scene
  // hovering at the threshold does not flicker between the two.
  double recover_factor = 1.5;
  int recover_sweeps = 10;
  double residual_sigma_floor_m = 0.01; // lower bound on the per-residual noise in the covariance
  double max_rms_residual_m = 0.3;      // a solve whose inlier RMS exceeds this is "lost"
};

// The bounded local map: a ring of keyframes with a capacity fixed at construction.
struct LocalMapConfig {
  std::size_t keyframes = 12;                 // ring capacity
  std::size_t max_points_per_keyframe = 6000; // features kept per keyframe after downsampling
  double voxel_size_m = 0.4;                  // keyframe features downsampled on this grid
  double keyframe_distance_m = 2.0;           // a new keyframe after this much travel...
  double keyframe_angle_deg = 5.0;            // ...or this much rotation
};

struct LidarOdometryConfig {
  RingRecoveryConfig rings;
  FeatureConfig features;
  MatchConfig match;
  DegeneracyConfig degeneracy;
  LocalMapConfig map;
  // IMU-aided prediction (inertial_prediction.hpp): off by default, and off whenever the sweep
  // comes without samples covering it (constant velocity then, as eq. 16).
  InertialConfig inertial;
  bool deskew = true;             // undistort with the predicted motion, then re-undistort
  int map_every_n_scans = 1;      // scan-to-map refinement rate (1 = every scan)
  // Scan-to-map matches every edge and planar candidate of the sweep, not only E_k and H_k (on a
  // flight deck the few surfaces facing along the deck are otherwise crowded out by the deck),
  // thinned to one per voxel of this size (the planar candidates and the paint points)...
  double map_source_voxel_m = 1.0;
  // ...and the edge candidates to one per voxel of this size. On the deck the edges carry what
  // its plane and its lines along it leave open (the along-deck motion), and they are few: the
  // rings cross a mast or a parked aircraft's edge 0.2-0.7 m apart within 40 m, so a 1 m grid
  // dropped one of every two or three. Lidar alone on nominal, seeds 1-12, first 60 s, ATE / the
  // largest translation error within 10 s (mean over the windows), with paint_weight 2: 0.7 m
  // 0.073 / 0.095 m, 1 m 0.092 / 0.106, 0.2 m 0.057 / 0.089 (paint_weight 1 and 1 m: 0.110 /
  // 0.112). Below 0.7 the weakly constrained corridor of the unit tests is no longer degenerate:
  // more points on its kerbs' ends lift the information above the threshold while their pull is
  // the association's toward the map's own pattern, and the solve lagged 2.0-2.3 m behind a
  // perfect IMU in 3 s (lidar_odometry_inertial_test). Time per sweep unchanged (~7 ms CPU).
  double map_source_edge_voxel_m = 0.7;
  std::size_t max_points = 140000;  // the largest sweep; buffers are allocated for it once
  int max_rings = 256;            // the largest beam count
};

}  // namespace deckloc::est::lo
