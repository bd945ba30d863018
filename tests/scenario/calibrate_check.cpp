// Scenario check of `deckloc calibrate` on a simulated recording (ctest label "scenario"):
//   1. `deckloc record` the first 2 s of `nominal` at 960x540 (the recording's calib.txt holds the
//      rig's nominal Tr; extrinsic_truth.csv the true extrinsic over time, mount vibration included);
//   2. move calib.txt's Tr 10 cm / 3 degrees off (issue 6's start error);
//   3. `deckloc calibrate` with calibration.max_frames = 1 and = 5, from three start directions;
//   4. read extrinsic.yaml's error against the recorded truth and check overlay.png is a colour
//      image of the camera's size. The bounds below say what is and is not achieved.
// Usage: calibrate_check DECKLOC SOURCE_DIR OUT_DIR
// Fails (exit 1) when a command fails, an output is missing or malformed, MI at the estimate is not
// above MI at the start, or an estimate's error is beyond the bounds below.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "estimation/calibration/mutual_information_calibration.hpp"
#include "sim_hal/replay/kitti_calib.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace {

constexpr double kDeg = M_PI / 180.0;
// Issue 6's figure for a single frame from 10 cm / 3 degrees: 2 cm / 0.3 degrees per axis.
constexpr double kIssueTranslationM = 0.02, kIssueRotationDeg = 0.3;
// What the check asserts, from what was measured (RelWithDebInfo; the check prints every figure).
// MI on the simulated deck is not robust yet, and the bounds say so:
// - start direction 0, 5 frames: rotation within the issue's 0.3 degrees (measured 0.25),
//   translation along camera x and z within 2 cm (measured 1.3 and 0.4 cm); along camera y, the
//   deck's normal, which MI on a flat textured deck leaves where it started, no worse than the
//   start plus 1 cm (measured 5.5 cm from 5.7).
// - every other run ends in another maximum: start direction 0 with 1 frame 1.2 degrees off about
//   the camera's z, directions 1 and 2 up to 3.3 degrees (from a 3 degree start) and 26 cm, some
//   axes on the search box's edge. Only a regression bound on rotation is asserted (translation
//   is held by the box alone, so a bound on it could not fail).
// With the simulated lidar firing at the same azimuths every sweep (before), direction 0 met the
// issue's figure from 1 frame too (0.09 degrees) and the others ended within 2.7 degrees: single
// frames are a draw of where the rings fall on the deck's texture.
constexpr std::size_t kCapturedDirection = 0;
constexpr int kCapturedFrames = 5;
constexpr double kMaxRotationDeg = 0.3;
constexpr double kMaxInPlaneTranslationM = 0.02;
constexpr double kMaxNormalTranslationGrowthM = 0.01;
constexpr double kMaxUncapturedRotationDeg = 3.5;
const std::vector<Eigen::Matrix<double, 6, 1>> kStartDirections = [] {
  std::vector<Eigen::Matrix<double, 6, 1>> d(3);
  d[0] << 1, -1, 1, 1, 1, -1;
  d[1] << -1, 1, -1, 1, -1, 1;
  d[2] << 1, 1, 0, 0, 1, 1;
  return d;
}();
const std::vector<int> kFrameCounts = {1, 5};

int fail(const std::string& what) {
  std::cerr << "calibrate_check: " << what << "\n";
  return 1;
}

int run(const std::string& cmd) {
  std::cout << "+ " << cmd << "\n" << std::flush;
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::vector<double> read_vector(const YAML::Node& n, const char* key) { return n[key].as<std::vector<double>>(); }

struct Errors {
  std::vector<double> t, r;
};

Errors errors_of(const YAML::Node& y, const char* key) { return {read_vector(y[key], "translation_m"), read_vector(y[key], "rotation_deg")}; }

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

void print(const char* what, const Errors& e) {
  std::printf("%s: t [%+.4f %+.4f %+.4f] m, r [%+.3f %+.3f %+.3f] deg\n", what, e.t[0], e.t[1], e.t[2], e.r[0], e.r[1],
              e.r[2]);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) return fail("usage: calibrate_check DECKLOC SOURCE_DIR OUT_DIR");
  const std::string deckloc = argv[1], source = argv[2], out = argv[3];
  namespace fs = std::filesystem;
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string seq = out + "/nominal_2s";
  if (run(deckloc + " record --config " + source + "/config/scenarios/nominal.yaml --set sim.duration_s=2 " +
          "--set sim.camera_scale=0.5 --out " + seq + " > " + out + "/record.log") != 0) {
    return fail("deckloc record failed (" + out + "/record.log)");
  }

  const deckloc::sim::KittiCalibration calib = deckloc::sim::read_kitti_calibration(seq + "/calib.txt");
  if (!calib.Tr) return fail(seq + "/calib.txt has no Tr");
  std::ifstream in(seq + "/calib.txt");
  std::vector<std::string> calib_lines;
  for (std::string line; std::getline(in, line);) calib_lines.push_back(line);
  in.close();
  const cv::Mat first_image = cv::imread(seq + "/image_0/000000.png", cv::IMREAD_UNCHANGED);
  if (first_image.empty()) return fail(seq + "/image_0/000000.png unreadable");

  int failures = 0;
  for (std::size_t d = 0; d < kStartDirections.size(); ++d) {
    // Tr 10 cm / 3 degrees off the recorded one along this direction (camera frame).
    Eigen::Matrix<double, 6, 1> off;
    off.head<3>() = 0.10 * kStartDirections[d].head<3>().normalized();
    off.tail<3>() = 3.0 * kDeg * kStartDirections[d].tail<3>().normalized();
    const Eigen::Isometry3d guess =
        deckloc::est::calib::perturbed_extrinsic(deckloc::sim::isometry_from_kitti(*calib.Tr), off);
    std::ostringstream text;
    for (const std::string& line : calib_lines) {
      if (line.rfind("Tr:", 0) != 0) {
        text << line << "\n";
        continue;
      }
      text << "Tr:" << std::setprecision(17);
      for (double v : deckloc::sim::kitti_from_isometry(guess)) text << ' ' << v;
      text << "\n";
    }
    std::ofstream(seq + "/calib.txt") << text.str();

    for (int frames : kFrameCounts) {
      const std::string cal = out + "/calibrate_d" + std::to_string(d) + "_f" + std::to_string(frames);
      const int rc = run(deckloc + " calibrate --config " + source + "/config/kitti.yaml --set replay.sequence_dir=" +
                         seq + " --set calibration.max_frames=" + std::to_string(frames) + " --out " + cal);
      if (rc != 0) return fail("deckloc calibrate exited " + std::to_string(rc));
      const YAML::Node y = YAML::LoadFile(cal + "/extrinsic.yaml");
      if (!y["error_against_recorded_truth"]) return fail(cal + "/extrinsic.yaml: no error against the recorded truth");
      const Errors start = errors_of(y, "initial_error_against_recorded_truth");
      const Errors e = errors_of(y, "error_against_recorded_truth");
      std::printf("start direction %zu, %d frame(s), %d points in view, status %s\n", d, frames,
                  y["points_in_view"].as<int>(), y["status"].as<std::string>().c_str());
      print("  start error", start);
      print("  final error", e);
      const bool issue_met = max_abs(e.t) <= kIssueTranslationM && max_abs(e.r) <= kIssueRotationDeg;
      std::printf("  issue 6 figure (<= %.2f m, <= %.1f deg per axis): %s\n", kIssueTranslationM, kIssueRotationDeg,
                  issue_met ? "met" : "NOT met");
      const double mi_start = y["mutual_information"]["initial"].as<double>();
      const double mi_final = y["mutual_information"]["final"].as<double>();
      std::printf("  MI %.4f at the start -> %.4f at the estimate\n", mi_start, mi_final);
      if (!(mi_final > mi_start)) return fail("MI did not rise from the start");
      const cv::Mat overlay = cv::imread(cal + "/overlay.png", cv::IMREAD_UNCHANGED);
      if (overlay.empty() || overlay.cols != first_image.cols || overlay.rows != first_image.rows ||
          overlay.channels() != 3) {
        return fail(cal + "/overlay.png is not a " + std::to_string(first_image.cols) + "x" +
                    std::to_string(first_image.rows) + " colour image");
      }
      const bool ok = d == kCapturedDirection && frames == kCapturedFrames
                          ? max_abs(e.r) <= kMaxRotationDeg && std::abs(e.t[0]) <= kMaxInPlaneTranslationM &&
                                std::abs(e.t[2]) <= kMaxInPlaneTranslationM &&
                                std::abs(e.t[1]) <= std::abs(start.t[1]) + kMaxNormalTranslationGrowthM
                          : max_abs(e.r) <= kMaxUncapturedRotationDeg;
      if (!ok) {
        std::printf("  FAILED: beyond the bounds\n");
        ++failures;
      }
    }
  }
  if (failures > 0) return fail(std::to_string(failures) + " run(s) beyond the bounds");
  std::cout << "calibrate_check: ok\n";
  return 0;
}
