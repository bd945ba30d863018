// The deckloc binary as a user meets it: help, bad configs, bad arguments.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"

namespace {

using Result = deckloc::test::CliResult;
using deckloc::test::run_deckloc;

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(Cli, HelpDocumentsEveryCommand) {
  const Result r = run_deckloc("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* cmd : {"deckloc run", "deckloc record", "deckloc eval", "deckloc calibrate"}) {
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd;
  }
  EXPECT_NE(r.out.find("overlay.png"), std::string::npos);  // calibrate's outputs
}

TEST(Cli, BadConfigPrintsOneLineAndExitsNonZero) {
  const std::string dir = std::filesystem::temp_directory_path() / ("deckloc_cli_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string cfg = dir + "/bad.yaml";
  std::ofstream(cfg) << "include: " << DECKLOC_SOURCE_DIR << "/config/base.yaml\nbackend: replay\n"
                     << "replay: {sequence_dir: /nowhere}\nloop: {mode: sideways}\n";
  const Result r = run_deckloc("run --config " + cfg + " --out " + dir + "/out");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("loop.mode"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sideways"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(Cli, BadOverrideIsRejectedLikeAFileValue) {
  const Result r = run_deckloc(std::string("run --config ") + DECKLOC_SOURCE_DIR +
                               "/config/kitti.yaml --set replay.sequence_dir=/x --set "
                               "capacity.camera_queue=0 --out /tmp/deckloc_cli_unused");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("capacity.camera_queue"), std::string::npos) << r.err;
}

TEST(Cli, MissingSequenceNamesTheFile) {
  const Result r = run_deckloc(std::string("run --config ") + DECKLOC_SOURCE_DIR +
                               "/config/kitti.yaml --set replay.sequence_dir=/nonexistent/seq "
                               "--out /tmp/deckloc_cli_unused");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("/nonexistent/seq"), std::string::npos) << r.err;
}

TEST(Cli, UnknownCommandAndMissingConfigsSaySo) {
  EXPECT_EQ(run_deckloc("fly").status, 2);
  const Result r = run_deckloc("calibrate --config /nonexistent/c.yaml --out /tmp/deckloc_cli_unused");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent/c.yaml"), std::string::npos) << r.err;
  // record exists: a missing config is a config error naming the file.
  const Result rec = run_deckloc("record --config /nonexistent/x.yaml --out /tmp/deckloc_cli_unused");
  EXPECT_EQ(rec.status, 2);
  EXPECT_NE(rec.err.find("/nonexistent/x.yaml"), std::string::npos) << rec.err;
}

}  // namespace

namespace {

// Without --config, `deckloc run` runs the simulator's nominal scenario (config/demo.yaml);
// overrides still apply, which keeps this check short.
// A summary line "  <name>  ATE RMSE <number> m" (column widths vary). Hand-written rather than
// std::regex: GCC 12 warns inside <regex> under the sanitizer build, and warnings are errors.
bool has_accuracy_line(const std::string& out, const std::string& name) {
  for (std::size_t at = out.find("\n"); at != std::string::npos; at = out.find("\n", at + 1)) {
    const std::size_t begin = out.find_first_not_of(' ', at + 1);
    if (begin == std::string::npos || begin == at + 1 || out.compare(begin, name.size(), name) != 0) continue;
    const std::size_t label = out.find_first_not_of(' ', begin + name.size());
    const std::string ate = "ATE RMSE ";
    if (label == begin + name.size() || label == std::string::npos || out.compare(label, ate.size(), ate) != 0) continue;
    const std::size_t number = label + ate.size();
    const std::size_t end = out.find_first_not_of("0123456789.", number);
    if (end > number && end != std::string::npos && out.compare(end, 2, " m") == 0) return true;
  }
  return false;
}

TEST(Cli, RunWithoutConfigRunsTheSimulatorDefault) {
  const std::string out = std::filesystem::temp_directory_path() /
                          ("deckloc_cli_default_" + std::to_string(getpid()));
  const Result r = run_deckloc("run --set sim.duration_s=1 --set sim.camera_scale=0.1 --out " + out);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("config/demo.yaml"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("deck_sim"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out + "/groundtruth.tum"));
  // The accuracy summary judges each estimate the run wrote against the ground truth.
  EXPECT_TRUE(has_accuracy_line(r.out, "lo.tum")) << r.out;
  EXPECT_TRUE(has_accuracy_line(r.out, "fused.tum")) << r.out;
  std::filesystem::remove_all(out);
}

}  // namespace
