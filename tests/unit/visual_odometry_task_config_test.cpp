// The visual odometry task's keys (config_types.hpp, VisualOdometryTaskConfig): the local bundle
// adjustment's mode and thread, their defaults, and one-line errors naming file, key, value and
// what is allowed.
#include <gtest/gtest.h>

#include "config_test_support.hpp"

namespace deckloc::app {
namespace {

using config_test::contains_all;
using config_test::kMinimalConfig;
using config_test::load_error;

ServiceConfig load(const std::string& extra) {
  return load_config_from_string(kMinimalConfig + extra, config_test::kTestSource, {});
}

TEST(VisualOdometryTaskConfig, BundleAdjustmentDefaultsToItsOwnLowPriorityThread) {
  const ServiceConfig cfg = load("");
  EXPECT_EQ(cfg.visual_odometry.bundle_adjustment.mode, BundleAdjustmentMode::kThread);
  EXPECT_EQ(cfg.visual_odometry.bundle_adjustment.cpu, 1);
  EXPECT_EQ(cfg.visual_odometry.bundle_adjustment.priority, 5);
}

TEST(VisualOdometryTaskConfig, BundleAdjustmentKeysAreReadAndWrittenBack) {
  const ServiceConfig cfg = load("visual_odometry:\n  bundle_adjustment: {mode: inline, cpu: -1, priority: 0}\n");
  EXPECT_EQ(cfg.visual_odometry.bundle_adjustment.mode, BundleAdjustmentMode::kInline);
  EXPECT_EQ(cfg.visual_odometry.bundle_adjustment.cpu, -1);
  EXPECT_EQ(cfg.visual_odometry.bundle_adjustment.priority, 0);
  const ServiceConfig again = load_config_from_string(to_yaml(cfg), "written.yaml", {});
  EXPECT_EQ(again.visual_odometry.bundle_adjustment.mode, BundleAdjustmentMode::kInline);
  EXPECT_EQ(again.visual_odometry.bundle_adjustment.cpu, -1);
}

TEST(VisualOdometryTaskConfig, BadBundleAdjustmentValuesNameKeyValueAndAllowed) {
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "visual_odometry:\n  bundle_adjustment: {mode: async}\n"),
                           {"test.yaml:10", "visual_odometry.bundle_adjustment.mode", "async", "thread", "inline"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "visual_odometry:\n  bundle_adjustment: {priority: 120}\n"),
                           {"test.yaml:10", "visual_odometry.bundle_adjustment.priority", "120", "99"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "visual_odometry:\n  bundle_adjustment: {threads: 2}\n"),
                           {"visual_odometry.bundle_adjustment.threads", "unknown key", "mode"}));
}

}  // namespace
}  // namespace deckloc::app
