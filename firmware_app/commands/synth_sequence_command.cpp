#include "firmware_app/commands/synth_sequence_command.hpp"

#include <exception>

#include "firmware_app/commands/numeric_argument.hpp"
#include "sim_hal/synthetic/synthetic_sequence.hpp"

namespace deckloc::app {
namespace {
constexpr const char* kUsage = "usage: deckloc synth-sequence --out DIR [--frames N] [--seed S]";
constexpr long kMaxFrames = 100000;
}  // namespace

int run_synth_sequence_command(const std::vector<std::string>& args, std::ostream& out,
                               std::ostream& err) {
  sim::SyntheticSequenceOptions options;
  std::string out_dir;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (i + 1 >= args.size() || (flag != "--out" && flag != "--frames" && flag != "--seed")) {
      err << "deckloc synth-sequence: " << (i + 1 >= args.size() ? flag + " needs a value"
                                                                : "unknown argument '" + flag + "'")
          << "\n" << kUsage << "\n";
      return 2;
    }
    const std::string& value = args[++i];
    std::string problem;
    if (flag == "--out") {
      out_dir = value;
    } else if (flag == "--frames") {
      long n = 0;
      problem = parse_integer_argument(flag, value, 1, kMaxFrames, n);
      options.frame_count = static_cast<int>(n);
    } else {
      long s = 0;
      problem = parse_integer_argument(flag, value, 0, 0x7fffffffL, s);
      options.seed = static_cast<std::uint64_t>(s);
    }
    if (!problem.empty()) {
      err << "deckloc synth-sequence: " << problem << "\n";
      return 2;
    }
  }
  if (out_dir.empty()) {
    err << "deckloc synth-sequence: --out DIR is required\n" << kUsage << "\n";
    return 2;
  }
  try {
    sim::write_synthetic_sequence(options, out_dir);
  } catch (const std::exception& e) {
    err << "deckloc synth-sequence: " << e.what() << "\n";
    return 1;
  }
  out << "wrote " << options.frame_count << " frames to " << out_dir << "\n";
  return 0;
}

}  // namespace deckloc::app
