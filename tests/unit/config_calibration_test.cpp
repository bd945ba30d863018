// The live calibration keys of the calibration: section and capacity.calibration_queue: their
// documented defaults, and a clear error naming the file, line, key, value and range.
#include <gtest/gtest.h>

#include "config_test_support.hpp"

namespace deckloc::app {
namespace {

using config_test::contains_all;
using config_test::kMinimalConfig;
using config_test::kTestSource;
using config_test::load_error;

TEST(ConfigCalibration, LiveKeysHaveTheirDocumentedDefaults) {
  const ServiceConfig cfg = load_config_from_string(kMinimalConfig, kTestSource, {});
  const CalibrationConfig& c = cfg.calibration;
  EXPECT_TRUE(c.online);
  EXPECT_EQ(c.window_pairs, 60);
  EXPECT_EQ(c.pair_span_s, 0.5);
  EXPECT_EQ(c.min_new_pairs, 2);
  EXPECT_EQ(c.recent_change_pairs, 8);
  EXPECT_EQ(c.recent_change_gate_chi2, 16.27);
  EXPECT_EQ(c.step_gate_deg, 1.0);
  EXPECT_EQ(c.step_confirm_pairs, 2);
  EXPECT_EQ(c.step_translation_sigma_m, 0.03);
  EXPECT_EQ(c.step_rotation_sigma_deg, 0.2);
  EXPECT_EQ(c.hold_translation_std_m, 0.05);
  EXPECT_EQ(c.hold_rotation_std_deg, 1.0);
  EXPECT_FALSE(c.apply_to_fusion);
  EXPECT_TRUE(c.write_overlay);
  EXPECT_EQ(cfg.capacity.calibration_queue, 128);
}

TEST(ConfigCalibration, ReadsTheLiveKeys) {
  const ServiceConfig cfg = load_config_from_string(
      kMinimalConfig +
          "calibration: {online: false, window_pairs: 20, pair_span_s: 0.3, apply_to_fusion: true, "
          "overlay_at_s: 3, change_confirmations: 4, recent_change_pairs: 0, step_gate_deg: 0, "
          "step_confirm_pairs: 3, hold_translation_std_m: 0, hold_rotation_std_deg: 2.5}\n"
          "capacity: {calibration_queue: 16}\n",
      kTestSource, {});
  EXPECT_FALSE(cfg.calibration.online);
  EXPECT_EQ(cfg.calibration.window_pairs, 20);
  EXPECT_EQ(cfg.calibration.pair_span_s, 0.3);
  EXPECT_TRUE(cfg.calibration.apply_to_fusion);
  EXPECT_EQ(cfg.calibration.overlay_at_s, 3.0);
  EXPECT_EQ(cfg.calibration.change_confirmations, 4);
  EXPECT_EQ(cfg.calibration.recent_change_pairs, 0);
  EXPECT_EQ(cfg.calibration.step_gate_deg, 0.0);
  EXPECT_EQ(cfg.calibration.step_confirm_pairs, 3);
  EXPECT_EQ(cfg.calibration.hold_translation_std_m, 0.0);
  EXPECT_EQ(cfg.calibration.hold_rotation_std_deg, 2.5);
  EXPECT_EQ(cfg.capacity.calibration_queue, 16);
}

TEST(ConfigCalibration, BadLiveValuesNameTheKeyValueAndRange) {
  EXPECT_EQ(load_error(kMinimalConfig + "calibration: {window_pairs: 2}\n"),
            "test.yaml:9: calibration.window_pairs: out of range (got '2'; allowed [4, 1000])");
  // The recent-pairs test needs twice its pairs in the window.
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "calibration: {window_pairs: 20, recent_change_pairs: 11}\n"),
                           {"calibration.recent_change_pairs: out of range", "got '11'", "[0, 10]"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "calibration: {pair_span_s: 0}\n"),
                           {"calibration.pair_span_s: out of range", "(0, 10]"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "calibration: {apply_to_fusion: maybe}\n"),
                           {"calibration.apply_to_fusion"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "capacity: {calibration_queue: 0}\n"),
                           {"capacity.calibration_queue: out of range", "[1, 65536]"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "calibration: {step_confirm_pairs: 0}\n"),
                           {"calibration.step_confirm_pairs: out of range", "got '0'", "[1, 16]"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "calibration: {step_gate_deg: -1}\n"),
                           {"calibration.step_gate_deg: out of range", "[0, 90]"}));
  EXPECT_TRUE(
      contains_all(load_error(kMinimalConfig + "calibration: {hold_translation_std_m: 11}\n"),
                   {"calibration.hold_translation_std_m: out of range", "got '11'", "[0, 10]"}));
  EXPECT_TRUE(
      contains_all(load_error(kMinimalConfig + "calibration: {hold_rotation_std_deg: -0.5}\n"),
                   {"calibration.hold_rotation_std_deg: out of range", "[0, 90]"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig, {"calibration.overlay_at_s=-1"}),
                           {"calibration.overlay_at_s: out of range", "[0, 86400]"}));
}

}  // namespace
}  // namespace deckloc::app
