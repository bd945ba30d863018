#pragma once
// One signal of a CAN message as the DBC declares it (config/deckloc.dbc): Intel byte order,
// a bit field in the 8-byte payload, physical = raw * factor + offset, limited to [min, max].
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace deckloc::app::can {

struct SignalSpec {
  const char* name;
  int start_bit;   // DBC start bit, Intel (little-endian) numbering: bit i is bit i%8 of byte i/8
  int length;      // bits, 1..32
  bool is_signed;  // two's complement raw value
  double factor;
  double offset;
  double minimum;  // physical limits; a value outside is sent at the limit and counted
  double maximum;
};

using Payload = std::array<std::uint8_t, 8>;

// A read-only view of contiguous elements (the project is C++17, before std::span).
template <typename T>
class ConstSpan {
 public:
  constexpr ConstSpan() = default;
  constexpr ConstSpan(const T* data, std::size_t size) : data_(data), size_(size) {}
  template <std::size_t N>
  constexpr ConstSpan(const std::array<T, N>& a) : data_(a.data()), size_(N) {}  // NOLINT: implicit by design
  ConstSpan(const std::vector<T>& v) : data_(v.data()), size_(v.size()) {}      // NOLINT
  constexpr const T* begin() const { return data_; }
  constexpr const T* end() const { return data_ + size_; }
  constexpr std::size_t size() const { return size_; }
  constexpr const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  const T* data_ = nullptr;
  std::size_t size_ = 0;
};

// Writes `value` into `payload`. Returns true when the value was outside [minimum, maximum] (or
// not a number) and was saturated: to the nearer limit, or to the minimum for NaN.
bool pack_signal(const SignalSpec& s, double value, Payload& payload);
// Writes a raw (already scaled) value; used for counters and checksums. Returns true on clamp.
bool pack_raw(const SignalSpec& s, std::int64_t raw, Payload& payload);

std::int64_t unpack_raw(const SignalSpec& s, const Payload& payload);
double unpack_signal(const SignalSpec& s, const Payload& payload);

}  // namespace deckloc::app::can
