#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace deckloc::app {

// deckloc calibrate --config FILE [--set key.path=value]... --out DIR: the camera-lidar extrinsic
// of a KITTI-layout sequence (replay.sequence_dir) by mutual information, from calib.txt's Tr.
// Writes DIR/extrinsic.yaml and DIR/overlay.png (with the initial guess when MI refuses). Exit 0
// when MI gave an estimate (converged, or at its iteration limit with a warning), 1 when it
// refused or an input could not be read or an output written, 2 for usage and config errors.
int run_calibrate_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace deckloc::app
