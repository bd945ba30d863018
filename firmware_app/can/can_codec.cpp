#include "firmware_app/can/can_codec.hpp"

#include <stdexcept>

namespace deckloc::app::can {

std::uint8_t frame_checksum(std::uint32_t id, const Payload& payload) {
  constexpr std::uint8_t kPolynomial = 0x1D, kInitial = 0xFF, kFinalXor = 0xFF;
  std::uint8_t crc = kInitial;
  auto feed = [&crc](std::uint8_t byte) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x80) ? static_cast<std::uint8_t>((crc << 1) ^ kPolynomial) : static_cast<std::uint8_t>(crc << 1);
    }
  };
  feed(static_cast<std::uint8_t>(id & 0xFF));
  feed(static_cast<std::uint8_t>((id >> 8) & 0xFF));
  for (std::size_t i = 0; i < 7; ++i) feed(payload[i]);
  return static_cast<std::uint8_t>(crc ^ kFinalXor);
}

EncodedFrame encode(const MessageSpec& spec, ConstSpan<double> values, std::uint8_t counter) {
  if (values.size() != spec.fields.size()) {
    throw std::logic_error(std::string(spec.name) + ": " + std::to_string(values.size()) + " values for " +
                           std::to_string(spec.fields.size()) + " fields");
  }
  EncodedFrame out;
  Payload payload{};
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (pack_signal(spec.fields[i], values[i], payload)) ++out.saturated_signals;
  }
  pack_raw(kCounterSignal, counter & 0x0F, payload);
  pack_raw(kChecksumSignal, frame_checksum(spec.id, payload), payload);
  out.frame.id = spec.id;
  out.frame.length = kClassicLength;
  for (std::size_t i = 0; i < payload.size(); ++i) out.frame.data[i] = payload[i];
  return out;
}

const char* to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kUnknownId: return "unknown id";
    case DecodeStatus::kNotClassic: return "not a classic standard-id frame";
    case DecodeStatus::kBadLength: return "wrong length";
    case DecodeStatus::kBadChecksum: return "checksum mismatch";
  }
  return "?";
}

DecodeStatus decode(const hal::CanFrame& frame, DecodedFrame& out) {
  if (frame.extended_id || frame.fd) return DecodeStatus::kNotClassic;
  const MessageSpec* spec = find_message(frame.id);
  if (spec == nullptr) return DecodeStatus::kUnknownId;
  if (frame.length != kClassicLength) return DecodeStatus::kBadLength;
  Payload payload{};
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = frame.data[i];
  if (frame_checksum(frame.id, payload) != static_cast<std::uint8_t>(unpack_raw(kChecksumSignal, payload))) {
    return DecodeStatus::kBadChecksum;
  }
  out.spec = spec;
  for (std::size_t i = 0; i < spec->fields.size(); ++i) out.values[i] = unpack_signal(spec->fields[i], payload);
  out.counter = static_cast<std::uint8_t>(unpack_raw(kCounterSignal, payload));
  return DecodeStatus::kOk;
}

CounterCheck CounterMonitor::accept(std::uint8_t counter, int* skipped) {
  counter &= 0x0F;
  if (skipped != nullptr) *skipped = 0;
  if (!seen_) {
    seen_ = true;
    last_ = counter;
    return CounterCheck::kFirst;
  }
  const int step = (counter - last_ + 16) % 16;
  last_ = counter;
  if (step == 1) return CounterCheck::kInSequence;
  if (step == 0) return CounterCheck::kRepeated;
  if (skipped != nullptr) *skipped = step - 1;
  return CounterCheck::kSkipped;
}

}  // namespace deckloc::app::can
