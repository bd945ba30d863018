#pragma once
// Runs the deckloc binary built with the tests (DECKLOC_BINARY) the way a user does, through the
// shell, and captures what it printed and its exit code: for tests of the command line's
// messages, outputs and exit codes.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace deckloc::test {

struct CliResult {
  int status = -1;  // the exit code; -1 when deckloc did not exit normally or could not start
  std::string out, err;
};

// `args` are appended to the binary's path as shell words (quote them if they need it). stderr
// goes through a scratch file named after the process (ctest runs tests in parallel processes).
inline CliResult run_deckloc(const std::string& args) {
  const std::string err_file =
      std::filesystem::temp_directory_path() / ("deckloc_cli_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string(DECKLOC_BINARY) + " " + args + " 2>" + err_file;
  CliResult r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) {
    r.err = "cannot start: " + cmd;
    return r;
  }
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p)) r.out += buf.data();
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream f(err_file);
  r.err.assign(std::istreambuf_iterator<char>(f), {});
  std::filesystem::remove(err_file);
  return r;
}

}  // namespace deckloc::test
