#pragma once
// Packs and unpacks deckloc's messages (can_message_set.hpp) into classic 8-byte CAN frames.
// Every frame carries a 4-bit rolling counter and an 8-bit CRC (CRC-8 SAE J1850: polynomial 0x1D,
// initial value 0xFF, final XOR 0xFF) over the id as two bytes (low, high) and payload bytes 0-6,
// so a receiver detects a stale, repeated, lost or corrupted frame and one sent under another id.
#include <array>
#include <cstdint>

#include "firmware_app/can/can_message_set.hpp"
#include "hal/messages.hpp"

namespace deckloc::app::can {

inline constexpr std::size_t kMaxSignalsPerMessage = 12;
inline constexpr std::uint8_t kClassicLength = 8;

std::uint8_t frame_checksum(std::uint32_t id, const Payload& payload);

struct EncodedFrame {
  hal::CanFrame frame;
  int saturated_signals = 0;  // values sent at a limit because they did not fit
};

// `values` holds one physical value per payload signal of `spec`, in its order.
EncodedFrame encode(const MessageSpec& spec, ConstSpan<double> values, std::uint8_t counter);

enum class DecodeStatus { kOk, kUnknownId, kNotClassic, kBadLength, kBadChecksum };
const char* to_string(DecodeStatus s);

struct DecodedFrame {
  const MessageSpec* spec = nullptr;
  std::array<double, kMaxSignalsPerMessage> values{};
  std::uint8_t counter = 0;
};

DecodeStatus decode(const hal::CanFrame& frame, DecodedFrame& out);

// One counter per transmitted message: 0, 1, ..., 15, 0, ...
class RollingCounter {
 public:
  std::uint8_t next() {
    const std::uint8_t c = value_;
    value_ = static_cast<std::uint8_t>((value_ + 1) & 0x0F);
    return c;
  }

 private:
  std::uint8_t value_ = 0;
};

// The receiving side of a counter: classifies each arrival against the previous one.
enum class CounterCheck { kFirst, kInSequence, kRepeated, kSkipped };
class CounterMonitor {
 public:
  // `skipped` (if not null) receives how many counter values were missed.
  CounterCheck accept(std::uint8_t counter, int* skipped = nullptr);

 private:
  bool seen_ = false;
  std::uint8_t last_ = 0;
};

}  // namespace deckloc::app::can
