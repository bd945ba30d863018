#include "firmware_app/output/tum_trajectory_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "eval_test_trajectories.hpp"

namespace deckloc::app {
namespace {

using TumTrajectoryIo = test::ScratchFileTest;  // removes the test's files

// Half a unit of the last printed digit, plus room for the double arithmetic around it.
constexpr double kTimeTolerance = 0.5e-9 + 1e-12;
constexpr double kPositionTolerance = 0.5e-6 + 1e-12;
constexpr double kQuaternionTolerance = 1e-9;

std::string write_text_file(const std::string& name, const std::string& text) {
  const std::string path = test::scratch_path(name);
  std::ofstream(path) << text;
  return path;
}

std::string read_text_file(const std::string& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// The message of the std::runtime_error that reading `text` as a TUM file throws.
std::string read_error(const std::string& text, std::string* path_out = nullptr) {
  const std::string path = write_text_file("bad.tum", text);
  if (path_out != nullptr) *path_out = path;
  try {
    read_tum_trajectory(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error reading:\n" << text;
  return {};
}

const std::string kHeader = "# t tx ty tz qx qy qz qw\n";
const std::string kGoodLine = "0.0 1 2 3 0 0 0 1\n";

TEST_F(TumTrajectoryIo, WriterPrintsFixedPrecisionAfterHeaderComment) {
  const std::string path = test::scratch_path("fixed.tum");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = est::rotation_from_rpy(0.0, 0.0, M_PI / 4);
  T.translation() = Eigen::Vector3d(1.0, -2.5, 0.125);
  write_tum_trajectory(path, {{1.5, T}}, "fused estimate");

  std::istringstream lines(read_text_file(path));
  std::string line;
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_EQ(line.front(), '#');
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_EQ(line, "# fused estimate");
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_EQ(line,
            "1.500000000 1.000000 -2.500000 0.125000 0.000000000 0.000000000 0.382683432 "
            "0.923879533");
  EXPECT_FALSE(std::getline(lines, line));
}

TEST_F(TumTrajectoryIo, RoundTripIsExactToPrintedPrecision) {
  const est::Trajectory original = test::make_curved_trajectory(/*count=*/25, /*dt_s=*/0.0333333);
  const std::string first = test::scratch_path("first.tum");
  write_tum_trajectory(first, original);
  const est::Trajectory read_back = read_tum_trajectory(first);

  ASSERT_EQ(read_back.size(), original.size());
  for (std::size_t i = 0; i < original.size(); ++i) {
    EXPECT_NEAR(read_back[i].t, original[i].t, kTimeTolerance) << i;
    EXPECT_LE((read_back[i].T.translation() - original[i].T.translation()).cwiseAbs().maxCoeff(),
              kPositionTolerance)
        << i;
    const Eigen::Quaterniond q_read(read_back[i].T.rotation());
    const Eigen::Quaterniond q_original(original[i].T.rotation());
    EXPECT_NEAR(q_read.angularDistance(q_original), 0.0, kQuaternionTolerance) << i;
  }
}

TEST_F(TumTrajectoryIo, RewritingWhatWasReadReproducesTheText) {
  // Unit quaternions with exact decimals: a quaternion printed to 9 decimals is only unit to
  // ~1e-9, so renormalising an arbitrary one may move its last digit.
  const std::string poses =
      "0.100000000 1.000000 -2.000000 3.500000 0.000000000 0.000000000 0.600000000 0.800000000\n"
      "0.200000000 1.250000 -2.125000 3.000001 0.000000000 0.000000000 0.000000000 1.000000000\n";
  const std::string first = write_text_file("first.tum", "# header\n" + poses);
  const std::string second = test::scratch_path("second.tum");
  write_tum_trajectory(second, read_tum_trajectory(first));
  const std::string rewritten = read_text_file(second);
  EXPECT_EQ(rewritten.substr(rewritten.size() - poses.size()), poses);
}

TEST_F(TumTrajectoryIo, WriterCanonicalisesQuaternionSign) {
  const std::string path = write_text_file("negative_w.tum", "0 0 0 0 0 0 -0.6 -0.8\n");
  const std::string copy = test::scratch_path("copy.tum");
  write_tum_trajectory(copy, read_tum_trajectory(path));
  const std::string text = read_text_file(copy);
  EXPECT_NE(text.find(" 0.000000000 0.000000000 0.600000000 0.800000000\n"), std::string::npos)
      << text;
  EXPECT_EQ(text.find('-'), std::string::npos) << "no negative zeros either:\n" << text;
}

TEST_F(TumTrajectoryIo, SkipsCommentsAndBlankLinesAndNormalisesQuaternions) {
  const std::string path = write_text_file(
      "comments.tum", kHeader + "\n   \n# another\n0.5 1 2 3 0 0 0 2\r\n\t1e0 +4 5 6 0 0 3 4\n");
  const est::Trajectory trajectory = read_tum_trajectory(path);
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_DOUBLE_EQ(trajectory[0].t, 0.5);
  EXPECT_TRUE(trajectory[0].T.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(trajectory[0].T.linear().isApprox(Eigen::Matrix3d::Identity()));
  EXPECT_DOUBLE_EQ(trajectory[1].t, 1.0);
  EXPECT_DOUBLE_EQ(trajectory[1].T.translation().x(), 4.0);
  const Eigen::Quaterniond q(trajectory[1].T.rotation());
  EXPECT_NEAR(std::abs(q.z()), 0.6, 1e-12);
  EXPECT_NEAR(std::abs(q.w()), 0.8, 1e-12);
}

TEST_F(TumTrajectoryIo, EqualTimestampsAreAccepted) {
  const std::string path = write_text_file("equal.tum", kGoodLine + kGoodLine);
  EXPECT_EQ(read_tum_trajectory(path).size(), 2u);
}

TEST_F(TumTrajectoryIo, EmptyFileGivesEmptyTrajectory) {
  EXPECT_TRUE(read_tum_trajectory(write_text_file("empty.tum", kHeader)).empty());
}

TEST_F(TumTrajectoryIo, SevenNumbersNameFileLineAndText) {
  std::string path;
  const std::string message = read_error(kHeader + kGoodLine + "0.1 1 2 3 0 0 1\n", &path);
  EXPECT_NE(message.find(path + ":3:"), std::string::npos) << message;
  EXPECT_NE(message.find("found 7"), std::string::npos) << message;
  EXPECT_NE(message.find("'0.1 1 2 3 0 0 1'"), std::string::npos) << message;
}

TEST_F(TumTrajectoryIo, NineNumbersAreRejected) {
  std::string path;
  const std::string message = read_error("0.1 1 2 3 0 0 0 1 9\n", &path);
  EXPECT_NE(message.find(path + ":1:"), std::string::npos) << message;
  EXPECT_NE(message.find("found 9"), std::string::npos) << message;
}

TEST_F(TumTrajectoryIo, TextFieldNamesFileLineAndField) {
  std::string path;
  const std::string message = read_error(kGoodLine + "\n0.1 1 two 3 0 0 0 1\n", &path);
  EXPECT_NE(message.find(path + ":3:"), std::string::npos) << message;
  EXPECT_NE(message.find("'two'"), std::string::npos) << message;
  EXPECT_NE(message.find("'0.1 1 two 3 0 0 0 1'"), std::string::npos) << message;
}

TEST_F(TumTrajectoryIo, NonFiniteNumberIsRejected) {
  std::string path;
  const std::string message = read_error("0.1 1 nan 3 0 0 0 1\n", &path);
  EXPECT_NE(message.find(path + ":1:"), std::string::npos) << message;
}

TEST_F(TumTrajectoryIo, ZeroQuaternionNamesFileAndLine) {
  std::string path;
  const std::string message = read_error(kGoodLine + "0.1 1 2 3 0 0 0 0\n", &path);
  EXPECT_NE(message.find(path + ":2:"), std::string::npos) << message;
  EXPECT_NE(message.find("quaternion"), std::string::npos) << message;
}

TEST_F(TumTrajectoryIo, DecreasingTimestampNamesFileAndLine) {
  std::string path;
  const std::string message =
      read_error(kHeader + "2.0 0 0 0 0 0 0 1\n# gap\n1.5 0 0 0 0 0 0 1\n", &path);
  EXPECT_NE(message.find(path + ":4:"), std::string::npos) << message;
  EXPECT_NE(message.find("earlier than 2.000000000 on line 2"), std::string::npos) << message;
}

TEST_F(TumTrajectoryIo, MissingFileIsNamed) {
  const std::string path = test::scratch_path("does_not_exist.tum");
  try {
    read_tum_trajectory(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(TumTrajectoryIo, WriterErrorsNameTheFile) {
  const std::string unwritable = test::scratch_path("no_such_dir/out.tum");
  try {
    TumTrajectoryWriter writer(unwritable);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(unwritable), std::string::npos) << e.what();
  }

  const std::string path = test::scratch_path("backwards.tum");
  TumTrajectoryWriter writer(path);
  writer.append({1.0, Eigen::Isometry3d::Identity()});
  try {
    writer.append({0.5, Eigen::Isometry3d::Identity()});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_EQ(writer.poses_written(), 1u);
  writer.close();
  EXPECT_EQ(read_tum_trajectory(path).size(), 1u);
}

TEST_F(TumTrajectoryIo, WriterFlushesOnClose) {
  const std::string path = test::scratch_path("flush.tum");
  TumTrajectoryWriter writer(path);
  writer.append({0.0, Eigen::Isometry3d::Identity()});
  writer.append({0.1, Eigen::Isometry3d::Identity()});
  writer.close();
  EXPECT_EQ(read_tum_trajectory(path).size(), 2u);
  EXPECT_THROW(writer.append({0.2, Eigen::Isometry3d::Identity()}), std::logic_error);
}

}  // namespace
}  // namespace deckloc::app
