// The service mode (DL_ModeRequest): which modes run the estimators and send the pose, and what a
// task sees of a pause, including one that began and ended between two of its inputs.
#include <gtest/gtest.h>

#include "firmware_app/runtime/service_mode.hpp"

namespace deckloc::app {
namespace {

using Step = PauseWatch::Step;

TEST(ServiceMode, StandbyAndMaintenancePauseTheEstimatorsAndOnlyLocalizeSendsThePose) {
  EXPECT_TRUE(estimators_run_in(ServiceMode::kLocalize));
  EXPECT_TRUE(estimators_run_in(ServiceMode::kCalibrateOnly));
  EXPECT_FALSE(estimators_run_in(ServiceMode::kStandby));
  EXPECT_FALSE(estimators_run_in(ServiceMode::kMaintenance));
  EXPECT_TRUE(pose_goes_out_in(ServiceMode::kLocalize));
  EXPECT_FALSE(pose_goes_out_in(ServiceMode::kCalibrateOnly));
  EXPECT_FALSE(pose_goes_out_in(ServiceMode::kStandby));
  EXPECT_FALSE(pose_goes_out_in(ServiceMode::kMaintenance));
  // Only maintenance stops the live calibration: in standby it keeps its estimate.
  EXPECT_TRUE(calibration_runs_in(ServiceMode::kStandby));
  EXPECT_TRUE(calibration_runs_in(ServiceMode::kLocalize));
  EXPECT_FALSE(calibration_runs_in(ServiceMode::kMaintenance));
}

TEST(ServiceMode, TheCalibrationPausesInMaintenanceAndRestartsOnceAfterIt) {
  using MStep = MaintenanceWatch::Step;
  ServiceModeSwitch mode;
  MaintenanceWatch calibration(mode);
  EXPECT_EQ(calibration.next(), MStep::kRun);
  mode.set(ServiceMode::kStandby);  // not a maintenance: no restart after it
  EXPECT_EQ(calibration.next(), MStep::kRun);
  mode.set(ServiceMode::kMaintenance);
  EXPECT_EQ(calibration.next(), MStep::kPaused);
  EXPECT_EQ(calibration.next(), MStep::kPaused);
  EXPECT_EQ(mode.pauses(), 1u);  // standby to maintenance is the same pause of the estimators
  mode.set(ServiceMode::kLocalize);
  EXPECT_EQ(calibration.next(), MStep::kRestart);
  EXPECT_EQ(calibration.next(), MStep::kRun);
  // A maintenance that began and ended between two periods still restarts it.
  mode.set(ServiceMode::kMaintenance);
  mode.set(ServiceMode::kCalibrateOnly);
  EXPECT_EQ(calibration.next(), MStep::kRestart);
  EXPECT_EQ(calibration.next(), MStep::kRun);
  EXPECT_EQ(mode.maintenances(), 2u);
}

TEST(ServiceMode, APauseIsSeenOnceAtItsStartAndOnceAtItsEnd) {
  ServiceModeSwitch mode;
  PauseWatch odometry(mode);
  EXPECT_EQ(mode.current(), ServiceMode::kLocalize);
  EXPECT_EQ(odometry.next(), Step::kRun);
  mode.set(ServiceMode::kStandby);
  EXPECT_EQ(odometry.next(), Step::kPause);
  EXPECT_EQ(odometry.mode(), ServiceMode::kStandby);
  EXPECT_EQ(odometry.next(), Step::kPaused);
  mode.set(ServiceMode::kCalibrateOnly);  // the estimators run in it
  EXPECT_EQ(odometry.next(), Step::kResume);
  EXPECT_EQ(odometry.mode(), ServiceMode::kCalibrateOnly);
  EXPECT_EQ(odometry.next(), Step::kRun);
  mode.set(ServiceMode::kLocalize);  // running to running: no restart
  EXPECT_EQ(odometry.next(), Step::kRun);
  EXPECT_EQ(mode.pauses(), 1u);
}

TEST(ServiceMode, APauseBetweenTwoInputsIsAResume) {
  // Fusion's inputs are the odometries' motions: in standby none arrive, so fusion may never see
  // the paused mode itself; its next input must still restart it.
  ServiceModeSwitch mode;
  PauseWatch fusion(mode);
  EXPECT_EQ(fusion.next(), Step::kRun);
  mode.set(ServiceMode::kStandby);
  mode.set(ServiceMode::kLocalize);
  EXPECT_EQ(fusion.next(), Step::kResume);
  EXPECT_EQ(fusion.next(), Step::kRun);
  // Standby twice is one pause.
  mode.set(ServiceMode::kStandby);
  mode.set(ServiceMode::kStandby);
  EXPECT_EQ(fusion.next(), Step::kPause);
  mode.set(ServiceMode::kLocalize);
  EXPECT_EQ(fusion.next(), Step::kResume);
  EXPECT_EQ(mode.pauses(), 2u);
}

TEST(ServiceMode, AWatchMadeAfterAPauseDoesNotResume) {
  ServiceModeSwitch mode;
  mode.set(ServiceMode::kStandby);
  mode.set(ServiceMode::kLocalize);
  PauseWatch late(mode);
  EXPECT_EQ(late.next(), Step::kRun);
}

}  // namespace
}  // namespace deckloc::app
