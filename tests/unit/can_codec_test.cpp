// The CAN message packing against the message table (which tests/hil/dbc_check.py holds against
// config/deckloc.dbc): round trips to the resolution, saturation, counters and checksums.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "firmware_app/can/can_codec.hpp"

namespace deckloc::app::can {
namespace {

std::vector<double> midpoints(const MessageSpec& m) {
  std::vector<double> v;
  for (const SignalSpec& s : m.fields) v.push_back(0.5 * (s.minimum + s.maximum));
  return v;
}

TEST(CanMessageSet, IdsUniqueSignalsFitAndDoNotOverlap) {
  std::set<std::uint32_t> ids;
  for (const MessageSpec& m : message_set()) {
    EXPECT_TRUE(ids.insert(m.id).second) << m.name;
    EXPECT_LT(m.id, 0x800u) << m.name;
    ASSERT_LE(m.fields.size(), kMaxSignalsPerMessage) << m.name;
    std::uint64_t used = 0;
    for (const SignalSpec& s : m.fields) {
      ASSERT_GE(s.start_bit, 0);
      ASSERT_LE(s.start_bit + s.length, kCounterSignal.start_bit) << m.name << "." << s.name;
      const std::uint64_t mask = ((s.length == 64 ? 0ull : (1ull << s.length)) - 1) << s.start_bit;
      EXPECT_EQ(used & mask, 0u) << m.name << "." << s.name << " overlaps";
      used |= mask;
      // The physical limits must lie on the raw grid and inside the field.
      const double lo = s.minimum / s.factor, hi = s.maximum / s.factor;
      EXPECT_NEAR(lo, std::round(lo), 1e-6) << s.name;
      EXPECT_NEAR(hi, std::round(hi), 1e-6) << s.name;
      const double raw_lo = s.is_signed ? -std::ldexp(1.0, s.length - 1) : 0.0;
      const double raw_hi = s.is_signed ? std::ldexp(1.0, s.length - 1) - 1 : std::ldexp(1.0, s.length) - 1;
      EXPECT_GE(std::round(lo), raw_lo) << s.name;
      EXPECT_LE(std::round(hi), raw_hi) << s.name;
    }
  }
}

TEST(CanCodec, EverySignalRoundTripsToItsResolution) {
  std::mt19937 rng(8);
  for (const MessageSpec& m : message_set()) {
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> values;
      for (const SignalSpec& s : m.fields) {
        values.push_back(std::uniform_real_distribution<double>(s.minimum, s.maximum)(rng));
      }
      if (trial == 0) for (std::size_t i = 0; i < values.size(); ++i) values[i] = m.fields[i].minimum;
      if (trial == 1) for (std::size_t i = 0; i < values.size(); ++i) values[i] = m.fields[i].maximum;
      const EncodedFrame e = encode(m, values, static_cast<std::uint8_t>(trial));
      EXPECT_EQ(e.saturated_signals, 0) << m.name;
      DecodedFrame d;
      ASSERT_EQ(decode(e.frame, d), DecodeStatus::kOk) << m.name;
      EXPECT_EQ(d.spec, &m);
      EXPECT_EQ(d.counter, trial % 16);
      for (std::size_t i = 0; i < values.size(); ++i) {
        EXPECT_LE(std::abs(d.values[i] - values[i]), 0.5 * m.fields[i].factor + 1e-9)
            << m.name << "." << m.fields[i].name << " = " << values[i];
      }
    }
  }
}

TEST(CanCodec, OutOfRangeValuesSaturateAndAreCounted) {
  const MessageSpec& pos = message(MessageId::kPosePosition);
  const std::vector<double> values = {600.0, -1e9, std::nan("")};
  const EncodedFrame e = encode(pos, values, 0);
  EXPECT_EQ(e.saturated_signals, 3);
  DecodedFrame d;
  ASSERT_EQ(decode(e.frame, d), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(d.values[pose_position::kX], 524.287);
  EXPECT_DOUBLE_EQ(d.values[pose_position::kY], -524.288);
  EXPECT_DOUBLE_EQ(d.values[pose_position::kZ], -20.48);
  // A value just inside its limit is not flagged; one just outside is.
  EXPECT_EQ(encode(pos, std::vector<double>{524.287, 0, 0}, 0).saturated_signals, 0);
  EXPECT_EQ(encode(pos, std::vector<double>{524.2876, 0, 0}, 0).saturated_signals, 1);
}

TEST(CanCodec, ChecksumCatchesCorruptionAndWrongId) {
  const MessageSpec& att = message(MessageId::kPoseAttitude);
  const EncodedFrame e = encode(att, midpoints(att), 3);
  DecodedFrame d;
  for (int byte = 0; byte < 8; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      hal::CanFrame f = e.frame;
      f.data[static_cast<std::size_t>(byte)] ^= static_cast<std::uint8_t>(1u << bit);
      EXPECT_EQ(decode(f, d), DecodeStatus::kBadChecksum) << byte << ":" << bit;
    }
  }
  hal::CanFrame other = e.frame;
  other.id = static_cast<std::uint32_t>(MessageId::kPosePosition);  // same payload under another id
  EXPECT_EQ(decode(other, d), DecodeStatus::kBadChecksum);
  other.id = 0x7FF;
  EXPECT_EQ(decode(other, d), DecodeStatus::kUnknownId);
  hal::CanFrame shorter = e.frame;
  shorter.length = 7;
  EXPECT_EQ(decode(shorter, d), DecodeStatus::kBadLength);
}

TEST(CanCodec, ChecksumIsCrc8SaeJ1850) {
  // The CRC-8 SAE J1850 check value: "123456789" gives 0x4B. Feed the same nine bytes as id
  // 0x3231 ("1", "2") and payload "3456789".
  Payload p{};
  const char* rest = "3456789";
  for (int i = 0; i < 7; ++i) p[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(rest[i]);
  EXPECT_EQ(frame_checksum(0x3231, p), 0x4B);
}

TEST(CanCodec, CountersRollAndGapsAreSeen) {
  RollingCounter c;
  for (int i = 0; i < 40; ++i) EXPECT_EQ(c.next(), i % 16);
  CounterMonitor m;
  EXPECT_EQ(m.accept(14), CounterCheck::kFirst);
  EXPECT_EQ(m.accept(15), CounterCheck::kInSequence);
  EXPECT_EQ(m.accept(0), CounterCheck::kInSequence);
  EXPECT_EQ(m.accept(0), CounterCheck::kRepeated);
  int skipped = 0;
  EXPECT_EQ(m.accept(4, &skipped), CounterCheck::kSkipped);
  EXPECT_EQ(skipped, 3);
}

TEST(CanCodec, SignedFieldsKeepTheirSign) {
  const MessageSpec& vel = message(MessageId::kVelocity);
  const EncodedFrame e = encode(vel, std::vector<double>{-0.001, -32.768, -0.01, 1}, 0);
  DecodedFrame d;
  ASSERT_EQ(decode(e.frame, d), DecodeStatus::kOk);
  EXPECT_NEAR(d.values[velocity::kVelX], -0.001, 1e-12);
  EXPECT_NEAR(d.values[velocity::kVelY], -32.768, 1e-12);
  EXPECT_NEAR(d.values[velocity::kYawRate], -0.01, 1e-12);
  EXPECT_EQ(d.values[velocity::kValid], 1.0);
}

}  // namespace
}  // namespace deckloc::app::can
