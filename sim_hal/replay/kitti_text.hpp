#pragma once
// Strict readers for the plain-text files of a KITTI sequence: times.txt (one time in seconds per
// line) and poses/NN.txt (12 numbers per line). Every error is a std::runtime_error whose message
// is one line in the form "FILE:LINE: what is wrong", so the user can open the file at that line.
#include <string>
#include <string_view>
#include <vector>

#include "hal/messages.hpp"
#include "hal/time.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::sim {

struct NumberedLine {
  int number = 0;  // 1-based, as editors show it
  std::string text;
};

// All lines of a text file, '\r' removed. Blank lines at the end are dropped (editors add them);
// a blank line before the last data line is kept so the caller can report it. Throws naming the
// file if it cannot be opened.
std::vector<NumberedLine> read_text_lines(const std::string& path);
// "FILE:LINE:", the start of every message about that line.
std::string line_prefix(const std::string& path, const NumberedLine& line);

std::vector<std::string_view> split_whitespace(std::string_view text);

// Parses the whole token as a finite number (locale-independent); false otherwise.
bool parse_finite_double(std::string_view token, double& value);

// Parses `tokens` as exactly `expected` numbers into `out`; throws "WHERE: expected N numbers,
// found M" or "WHERE: 'TOKEN' is not a number". `where` is the "FILE:LINE: key 'K'" prefix.
void parse_numbers(const std::vector<std::string_view>& tokens, std::size_t expected,
                   const std::string& where, double* out);

// Reads a timestamps file (seconds, one per line) as nanoseconds. Throws "FILE:LINE: ..." on an
// unreadable line (quoting its text) or a time not after the previous line's.
std::vector<TimeNs> read_timestamps_file(const std::string& path);

// Reads a KITTI poses file: one 3x4 row-major matrix per line. Throws "FILE:LINE: ..." on error.
std::vector<KittiMatrix3x4> read_kitti_poses_file(const std::string& path);

// Reads a TUM trajectory (t tx ty tz qx qy qz qw per line, '#' comments) as stamped poses, e.g.
// the deck-frame ground truth deckloc's recordings keep beside the KITTI poses. Throws
// "FILE:LINE: ..." on a malformed line, a time not after the previous one, or a quaternion
// that is not unit.
std::vector<hal::PoseStamped> read_tum_poses_file(const std::string& path);

}  // namespace deckloc::sim
