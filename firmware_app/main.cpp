// deckloc: the onboard localization service. One binary, one subcommand per use; see --help.
#include <iostream>
#include <string>
#include <vector>

#include "firmware_app/commands/calibrate_command.hpp"
#include "firmware_app/commands/eval_command.hpp"
#include "firmware_app/commands/record_command.hpp"
#include "firmware_app/commands/run_command.hpp"
#include "firmware_app/commands/synth_sequence_command.hpp"

namespace {

constexpr const char* kHelp = R"(deckloc - stereo camera + lidar localization on a carrier flight deck

usage:
  deckloc run [--config FILE] [--set key.path=value]... --out DIR
      Runs the service until the input ends or SIGINT/SIGTERM, writing into DIR:
      groundtruth.tum (when the input has it), health.csv, timing.csv, metrics.json,
      config.yaml (the effective configuration). Without --config it runs the embedded
      default config/demo.yaml: the simulator's nominal deck scenario, first 40 s, 960x540.
      vo.tum and lo.tum (the two odometries), fused.tum and predicted.tum (fusion),
      extrinsic.csv and overlay.png (calibration), and report.html; the summary gives each
      trajectory's accuracy against ground truth.
      Example (KITTI):  deckloc run --config config/kitti.yaml \
                          --set replay.sequence_dir=PATH/sequences/00 --out out/kitti00
  deckloc eval --gt A.tum --est B.tum [--json FILE] [--format text|json]
      Prints ATE (unaligned and SE(3)-aligned) and RPE over 10 m segments.
  deckloc record --config FILE [--set key.path=value]... --out DIR
      Writes the input's sensor stream as a KITTI-layout dataset that backend: replay reads,
      plus each point's ring and time (velodyne_ring_time/), imu.csv, the deck-frame
      groundtruth.tum and, from the simulator, extrinsic_truth.csv; replaying it gives the
      same outputs as the live run. Example:
        deckloc record --config config/scenarios/nominal.yaml --out out/nominal_dataset
        deckloc run --config config/scenarios/nominal.yaml --set backend=replay \
            --set replay.sequence_dir=out/nominal_dataset --out out/nominal_replayed
  deckloc calibrate --config FILE --set replay.sequence_dir=DIR [--set key.path=value]... --out OUT
      The camera-lidar extrinsic of a KITTI-layout sequence (image_0/, velodyne/, calib.txt with
      P0 and Tr as the initial guess) by mutual information over up to calibration.max_frames
      scans, each with its nearest image. Writes OUT/extrinsic.yaml (also as KITTI's Tr line) and
      OUT/overlay.png (the lidar points coloured by intensity on the image, projected with the
      estimate). Example:
        deckloc calibrate --config config/kitti.yaml --set replay.sequence_dir=PATH/00 --out out/cal
  deckloc synth-sequence --out DIR [--frames N] [--seed S]
      Writes a small synthetic KITTI-layout sequence (analytic scene, no simulator), used by
      the tests.
  deckloc --help | --version

Configuration: YAML read once at start-up and validated completely; see config/base.yaml.
Exit codes: 0 success, 1 runtime failure, 2 usage or configuration error.
)";

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> all(argv + 1, argv + argc);
  if (all.empty() || all[0] == "--help" || all[0] == "-h" || all[0] == "help") {
    std::cout << kHelp;
    return all.empty() ? 2 : 0;
  }
  if (all[0] == "--version") {
    std::cout << "deckloc " << DECKLOC_VERSION << "\n";
    return 0;
  }
  const std::string& cmd = all[0];
  const std::vector<std::string> rest(all.begin() + 1, all.end());
  if (cmd == "run") return deckloc::app::run_run_command(rest, std::cout, std::cerr);
  if (cmd == "eval") return deckloc::app::run_eval_command(rest, std::cout, std::cerr);
  if (cmd == "synth-sequence") {
    return deckloc::app::run_synth_sequence_command(rest, std::cout, std::cerr);
  }
  if (cmd == "record") return deckloc::app::run_record_command(rest, std::cout, std::cerr);
  if (cmd == "calibrate") return deckloc::app::run_calibrate_command(rest, std::cout, std::cerr);
  std::cerr << "deckloc: unknown command '" << cmd << "' (see deckloc --help)\n";
  return 2;
}
