// Scenario check of the live calibration task of `deckloc run` (ctest label "scenario"):
//   1. run the first 20 s of `nominal` at 960x540 (the demo's camera size) with the camera
//      installed off its configured mount (kInstallation: a mount shift at 0 s);
//   2. extrinsic.csv: one row per published estimate with the simulator's true_* columns; the last
//      estimate's rotation about the camera's x and y within issue 6's 0.2 degrees, the
//      unobserved parts (the camera's centre, the rotation about its optical axis) held where the
//      first estimate had them, and the status saying the axes are unobservable;
//   3. overlay.png: a colour image of the camera's size; config.yaml carries the calibration keys;
//   4. health.csv: a calibration row at each change of extrinsic.csv's status, naming the status;
//      no mount change on nominal;
//   5. a knock (extrinsic_shift's 5 cm / 2 degrees, 10 s into a 16 s run at 960x540): taken within
//      kMaxKnockDelayS, no change before it, and the estimate after it within the bounds below.
// Usage: live_calibration_check DECKLOC SOURCE_DIR OUT_DIR. Exit 1 on any failure.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "estimation/calibration/extrinsic_estimate.hpp"
#include "firmware_app/output/run_report_inputs.hpp"

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kRunSeconds = 20.0;
// What the check asserts, from what was measured when written (the check prints every figure).
// The installation error: 1 / -1 / 1 cm and 0.5 / -0.5 / 0.3 degrees (roll, pitch, yaw of the
// mount). Taxiing observes the camera's rotation about its x and y (through the direction the
// camera travels) and neither its centre nor its rotation about the optical axis (the direction of
// travel), which are held (unobserved_direction_hold.hpp) and reported: the 1 cm / 0.2
// degrees are NOT met for those on the simulated deck, whatever the installation error.
// Measured at 19.5 s: rotation about x / y 0.05 / -0.07 degrees off (0.57 / 0.17 at the first
// estimate, 2.5 s), about z 0.30 throughout, the camera's centre 0.96 / 1.00 / 1.01 cm off
// throughout. Without the hold and the mount's covariance (mount_covariance()) the centre moved by
// 4-5 cm as the rotation was corrected.
constexpr const char* kInstallation =
    "{sensor: camera, start_s: 0, ramp_s: 0.05, xyz_m: [0.01, -0.01, 0.01], rpy_deg: [0.5, -0.5, "
    "0.3]}";
constexpr double kMaxObservedRotationErrorDeg = 0.2;
constexpr double kMaxHeldRotationChangeDeg = 0.1;
constexpr double kMaxHeldCentreChangeM = 0.003;
constexpr std::size_t kMinRows = 10;  // one solve per second from a few seconds in
// The knock: measured at half size, taken 2.5 s after it (its span, two confirming pairs, the
// next solve), then 1.35 / 0.60 / -2.88 cm and -0.09 / -0.03 / 0.11 degrees off (X's translation
// and rotation, camera axes; 15 / 7 cm and 1.7 degrees untaken). The rotation bound is the issue's;
// the translation is the knock's span's (both odometries' translation errors over ~1 s), which
// taxiing does not refine: the 1 cm is NOT met and its bound is a regression bound.
constexpr double kKnockAtS = 10.0;
constexpr double kKnockRunSeconds = 16.0;
constexpr double kMaxKnockDelayS = 4.0;
constexpr double kMaxAfterKnockTranslationErrorM = 0.04;
constexpr double kMaxAfterKnockRotationErrorDeg = 0.2;

bool fail(const std::string& what) {
  std::cerr << "live_calibration_check: " << what << "\n";
  return false;
}

namespace report = deckloc::app::report;
using ExtrinsicTable = report::LoadedRows<report::ExtrinsicRow>;
using HealthTable = report::LoadedRows<report::HealthRow>;

// Check 4: the statuses extrinsic.csv changes through, in order, are those of health.csv's
// calibration rows (whose reason starts with the status).
bool check_status_rows(const ExtrinsicTable& extrinsic, const HealthTable& health) {
  std::vector<std::string> changes, rows;
  for (const report::ExtrinsicRow& r : extrinsic.rows) {
    if (r.status.empty()) return fail("extrinsic.csv: a row without a status");
    if (changes.empty() || changes.back() != r.status) changes.push_back(r.status);
  }
  if (!health.problems.empty()) return fail("health.csv: " + health.problems.front());
  for (const report::HealthRow& r : health.rows) {
    if (r.source != "calibration" || r.reason.find("no overlay.png") != std::string::npos) continue;
    rows.push_back(r.reason.substr(0, r.reason.find(':')));
  }
  std::cout << "calibration status changes: " << changes.size() << " in extrinsic.csv, " << rows.size()
            << " rows in health.csv\n";
  if (changes.empty()) return fail("extrinsic.csv has no status");
  if (rows != changes) return fail("health.csv's calibration rows do not follow extrinsic.csv's status changes");
  return true;
}

// The stamp of the first extrinsic.csv row with a mount change taken (changes_detected > 0), -1
// when there is none; false when its changes_detected column cannot be read. `loaded` has been
// checked for problems.
bool first_change_s(const ExtrinsicTable& loaded, double& stamp_s) {
  stamp_s = -1;
  for (const auto& r : loaded.rows) {
    if (!r.changes_detected) return fail("extrinsic.csv: a row without changes_detected");
    if (*r.changes_detected > 0 && stamp_s < 0) stamp_s = r.stamp_s;
  }
  return !loaded.rows.empty() || fail("extrinsic.csv has no rows");
}

bool run_deckloc(const std::string& deckloc, const std::string& config, const std::string& args,
                 const std::string& out_dir) {
  std::filesystem::remove_all(out_dir);
  std::filesystem::create_directories(out_dir);
  std::ostringstream cmd;
  cmd << deckloc << " run --config " << config << " --set sim.camera_scale=0.5" << args << " --out "
      << out_dir << " > " << out_dir << "/run.log 2>&1";
  if (std::system(cmd.str().c_str()) != 0) return fail("deckloc run failed: see " + out_dir + "/run.log");
  return true;
}

// Check 5.
bool check_knock(const std::string& deckloc, const std::string& source_dir,
                 const std::string& out_dir, const std::string& extra_run_args) {
  std::ostringstream args;
  args << " --set sim.duration_s=" << kKnockRunSeconds
       << " --set 'sim.mount_shifts=[{sensor: camera, start_s: " << kKnockAtS
       << ", ramp_s: 0.2, xyz_m: [0.03, -0.03, 0.0283], rpy_deg: [1.2, -1.0, 1.2]}]'"
       << extra_run_args;
  if (!run_deckloc(deckloc, source_dir + "/config/scenarios/extrinsic_shift.yaml", args.str(),
                   out_dir))
    return false;
  const ExtrinsicTable loaded = report::read_extrinsic_csv(out_dir + "/extrinsic.csv");
  if (!loaded.problems.empty()) return fail("extrinsic.csv: " + loaded.problems.front());
  double taken_at_s = -1;
  if (!first_change_s(loaded, taken_at_s)) return false;
  std::cout << "knock at " << kKnockAtS << " s taken at " << taken_at_s << " s\n";
  if (taken_at_s < 0) return fail("the knock was not taken");
  if (taken_at_s <= kKnockAtS) return fail("a mount change before the knock");
  if (taken_at_s > kKnockAtS + kMaxKnockDelayS) return fail("the knock was taken too late");
  if (loaded.rows.empty() || !loaded.rows.back().truth)
    return fail("extrinsic.csv: no row with the truth");
  const auto& last = loaded.rows.back();
  const deckloc::est::calib::Vector6 e =
      deckloc::est::calib::extrinsic_difference(last.estimate, *last.truth);
  std::cout << "after the knock, at " << last.stamp_s << " s: error t [" << e[0] * 100 << ", "
            << e[1] * 100 << ", " << e[2] * 100 << "] cm, r [" << e[3] / kDeg << ", " << e[4] / kDeg
            << ", " << e[5] / kDeg << "] deg\n";
  bool ok = true;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(e[i]) > kMaxAfterKnockTranslationErrorM)
      ok = fail("after the knock: translation axis " + std::to_string(i));
    if (std::abs(e[3 + i]) > kMaxAfterKnockRotationErrorDeg * kDeg)
      ok = fail("after the knock: rotation axis " + std::to_string(i));
  }
  return ok;
}

bool check(const std::string& deckloc, const std::string& source_dir, const std::string& out_dir,
           const std::string& extra_run_args) {
  std::ostringstream args;
  args << " --set sim.duration_s=" << kRunSeconds << " --set 'sim.mount_shifts=[" << kInstallation
       << "]'" << extra_run_args;
  if (!run_deckloc(deckloc, source_dir + "/config/scenarios/nominal.yaml", args.str(), out_dir))
    return false;

  const ExtrinsicTable loaded = report::read_extrinsic_csv(out_dir + "/extrinsic.csv");
  if (!loaded.present) return fail("no extrinsic.csv");
  if (!loaded.problems.empty()) return fail("extrinsic.csv: " + loaded.problems.front());
  if (loaded.rows.size() < kMinRows) {
    return fail("extrinsic.csv has " + std::to_string(loaded.rows.size()) + " rows, expected at least " +
                std::to_string(kMinRows));
  }
  for (const auto& r : loaded.rows) {
    if (!r.truth) return fail("extrinsic.csv: a row without the simulator's true_* columns");
  }
  bool ok = true;
  namespace ca = deckloc::est::calib;
  const auto centre_error = [](const report::ExtrinsicRow& r) {
    return Eigen::Vector3d(ca::camera_centre_in_lidar(r.estimate) -
                           ca::camera_centre_in_lidar(*r.truth));
  };

  const auto& first = loaded.rows.front();
  const auto& last = loaded.rows.back();
  const ca::Vector6 e0 = ca::extrinsic_difference(first.estimate, *first.truth);
  const ca::Vector6 e = ca::extrinsic_difference(last.estimate, *last.truth);
  const Eigen::Vector3d c0 = centre_error(first), c = centre_error(last);
  std::cout << std::fixed << std::setprecision(3) << "first estimate at " << first.stamp_s
            << " s, rotation error [" << e0[3] / kDeg << ", " << e0[4] / kDeg << ", "
            << e0[5] / kDeg << "] deg (camera frame), camera centre error [" << c0[0] * 100 << ", "
            << c0[1] * 100 << ", " << c0[2] * 100 << "] cm (lidar frame)\n"
            << "last estimate at " << last.stamp_s << " s, rotation error [" << e[3] / kDeg << ", "
            << e[4] / kDeg << ", " << e[5] / kDeg << "] deg, camera centre error [" << c[0] * 100
            << ", " << c[1] * 100 << ", " << c[2] * 100 << "] cm, status " << last.status << ", "
            << loaded.rows.size() << " rows\n";
  for (int i = 3; i < 5; ++i) {
    if (std::abs(e[i]) > kMaxObservedRotationErrorDeg * kDeg)
      ok = fail("rotation error beyond the bound about camera axis " + std::to_string(i - 3));
  }
  if (std::abs(e[5] - e0[5]) > kMaxHeldRotationChangeDeg * kDeg)
    ok = fail("the rotation about the optical axis, unobserved, was not held");
  if ((c - c0).norm() > kMaxHeldCentreChangeM)
    ok = fail("the camera's centre, unobserved, was not held");
  if (last.status != "unobservable_axes")
    ok = fail("the status does not say the axes are unobservable");
  // health.csv says what is held (the rotation about the optical axis and the whole translation).
  const HealthTable health = report::read_health_csv(out_dir + "/health.csv");
  bool held_named = false;
  for (const auto& r : health.rows) {
    if (r.source == "calibration" && r.reason.rfind("unobservable_axes", 0) == 0)
      held_named = r.reason.find("held as unobserved: 3 translation and 1 rotation directions") !=
                   std::string::npos;
  }
  if (!held_named)
    ok = fail("health.csv's unobservable_axes row does not name the held directions");

  const cv::Mat overlay = cv::imread(out_dir + "/overlay.png", cv::IMREAD_UNCHANGED);
  if (overlay.empty()) return fail("overlay.png missing or unreadable");
  if (overlay.cols != 960 || overlay.rows != 540 || overlay.channels() != 3) {
    ok = fail("overlay.png is " + std::to_string(overlay.cols) + "x" + std::to_string(overlay.rows) + "x" +
              std::to_string(overlay.channels()) + ", expected 960x540x3");
  }
  std::ifstream config(out_dir + "/config.yaml");
  const std::string text((std::istreambuf_iterator<char>(config)), std::istreambuf_iterator<char>());
  if (text.find("apply_to_fusion") == std::string::npos || text.find("calibration_queue") == std::string::npos) {
    ok = fail("config.yaml lacks the live calibration keys");
  }
  double change_s = -1;
  if (!first_change_s(loaded, change_s)) return false;
  if (change_s >= 0) ok = fail("a mount change on nominal, at " + std::to_string(change_s) + " s");
  return check_status_rows(loaded, health) && ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: live_calibration_check DECKLOC SOURCE_DIR OUT_DIR [deckloc run arguments...]\n";
    return 2;
  }
  std::string extra_run_args;
  for (int i = 4; i < argc; ++i) extra_run_args += std::string(" '") + argv[i] + "'";  // the shell must not glob "[0]"
  const bool nominal_ok = check(argv[1], argv[2], argv[3], extra_run_args);
  const bool knock_ok =
      check_knock(argv[1], argv[2], std::string(argv[3]) + "_knock", extra_run_args);
  return nominal_ok && knock_ok ? 0 : 1;
}
