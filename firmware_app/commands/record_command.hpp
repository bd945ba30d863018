#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace deckloc::app {

// `deckloc record --config FILE [--set key=value]... --out DIR` (args after "record"): writes
// the configured backend's sensor stream as a KITTI-layout dataset that `backend: replay` reads,
// plus imu.csv and, from the simulator, extrinsic_truth.csv. Exit 0 ok, 1 failure, 2 usage.
int run_record_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace deckloc::app
