#include "sim_hal/replay/kitti_calib.hpp"

#include <fstream>
#include <stdexcept>

#include "sim_hal/replay/kitti_text.hpp"

namespace deckloc::sim {

namespace {

// Indices into a row-major 3x4 projection matrix.
constexpr std::size_t kFx = 0, kCx = 2, kTx = 3, kFy = 5, kCy = 6;

struct CalibLine {
  std::string key;
  std::vector<std::string_view> values;
};

// Splits "KEY: v1 v2 ..." at the first colon; the colon is what makes a line a calib entry.
CalibLine split_calib_line(const std::string& text, const std::string& where) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) {
    throw std::runtime_error(where + " expected 'KEY: numbers', found '" + text + "'");
  }
  const std::vector<std::string_view> key_tokens =
      split_whitespace(std::string_view(text).substr(0, colon));
  if (key_tokens.size() != 1) {
    throw std::runtime_error(where + " expected one key before ':', found '" +
                             text.substr(0, colon) + "'");
  }
  return {std::string(key_tokens[0]), split_whitespace(std::string_view(text).substr(colon + 1))};
}

// Where each known key is stored; nullptr for keys this reader does not use.
std::optional<KittiMatrix3x4>* slot_for_key(const std::string& key, KittiCalibration& calib,
                                            std::optional<KittiMatrix3x4>& p0) {
  if (key == "P0") return &p0;
  if (key == "P1") return &calib.P1;
  if (key == "P2") return &calib.P2;
  if (key == "P3") return &calib.P3;
  // Odometry calib.txt calls it Tr; the raw-data calib_velo_to_cam.txt style says Tr_velo_to_cam.
  if (key == "Tr" || key == "Tr_velo_to_cam") return &calib.Tr;
  return nullptr;
}

void require_positive_focal_length(const KittiMatrix3x4& P, const std::string& where) {
  if (!(P[kFx] > 0.0) || !(P[kFy] > 0.0)) {
    throw std::runtime_error(where + ": focal lengths P(0,0) and P(1,1) must be positive, found " +
                             std::to_string(P[kFx]) + " and " + std::to_string(P[kFy]));
  }
}

}  // namespace

hal::CameraInfo KittiCalibration::camera_info() const {
  hal::CameraInfo info;
  info.fx = P0[kFx];
  info.fy = P0[kFy];
  info.cx = P0[kCx];
  info.cy = P0[kCy];
  if (P1) {
    // P1 = K [I | t] with t = (-b, 0, 0) in cam0 coordinates, so P1(0,3) = -fx * b.
    info.baseline_m = -(*P1)[kTx] / (*P1)[kFx];
    info.has_right = true;
  }
  return info;
}

std::optional<hal::Pose3> KittiCalibration::T_camera_lidar() const {
  if (!Tr) return std::nullopt;
  return pose_from_isometry(isometry_from_kitti(*Tr));
}

KittiCalibration parse_kitti_calibration(std::istream& in, const std::string& source_name) {
  KittiCalibration calib;
  std::optional<KittiMatrix3x4> p0;
  std::string text;
  int line_number = 0;
  while (std::getline(in, text)) {
    ++line_number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (split_whitespace(text).empty()) continue;
    const std::string where = source_name + ":" + std::to_string(line_number) + ":";
    const CalibLine line = split_calib_line(text, where);
    std::optional<KittiMatrix3x4>* slot = slot_for_key(line.key, calib, p0);
    if (slot == nullptr) continue;
    const std::string key_where = where + " key '" + line.key + "'";
    if (slot->has_value()) throw std::runtime_error(key_where + ": given twice");
    KittiMatrix3x4 m{};
    parse_numbers(line.values, m.size(), key_where, m.data());
    if (line.key[0] == 'P') require_positive_focal_length(m, key_where);
    *slot = m;
  }
  if (!p0) throw std::runtime_error(source_name + ": missing P0 (the left camera projection)");
  calib.P0 = *p0;
  return calib;
}

KittiCalibration read_kitti_calibration(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  return parse_kitti_calibration(in, path);
}

}  // namespace deckloc::sim
