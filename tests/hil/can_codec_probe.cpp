// Prints deckloc's CAN message table and frames the project's encoder makes from random values
// (some deliberately out of range), for dbc_check.py to decode with the DBC alone.
// Output lines:
//   MSG name id_hex direction cycle_ms signal...
//   FRAME name id_hex data_hex saturated value...
#include <cstdio>
#include <random>
#include <vector>

#include "firmware_app/can/can_codec.hpp"

int main(int argc, char** argv) {
  using namespace deckloc::app::can;
  const int frames_per_message = argc > 1 ? std::atoi(argv[1]) : 50;
  for (const MessageSpec& m : message_set()) {
    std::printf("MSG %s %03X %s %d", m.name, m.id, m.direction == Direction::kTransmit ? "tx" : "rx",
                m.default_cycle_ms);
    for (const SignalSpec& s : m.fields) std::printf(" %s", s.name);
    std::printf(" %s %s\n", kCounterSignal.name, kChecksumSignal.name);
  }
  std::mt19937 rng(2026);
  for (const MessageSpec& m : message_set()) {
    RollingCounter counter;
    for (int k = 0; k < frames_per_message; ++k) {
      std::vector<double> values;
      for (const SignalSpec& s : m.fields) {
        const double span = s.maximum - s.minimum;
        // Every fifth frame reaches up to 20 % beyond the limits, to exercise saturation.
        const double margin = k % 5 == 4 ? 0.2 * span : 0.0;
        values.push_back(std::uniform_real_distribution<double>(s.minimum - margin, s.maximum + margin)(rng));
      }
      const EncodedFrame e = encode(m, values, counter.next());
      std::printf("FRAME %s %03X ", m.name, e.frame.id);
      for (int i = 0; i < e.frame.length; ++i) std::printf("%02X", e.frame.data[static_cast<std::size_t>(i)]);
      std::printf(" %d", e.saturated_signals);
      for (double v : values) std::printf(" %.17g", v);
      std::printf("\n");
    }
  }
  return 0;
}
