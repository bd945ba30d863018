#include "firmware_app/commands/calibrate_command_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::app {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr int kOverlayReferenceWidthPx = 640;  // points are drawn 1 px wide at this width, wider above

void put_vector(YAML::Emitter& out, const char* key, const Eigen::Ref<const Eigen::VectorXd>& v) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < v.size(); ++i) out << v[i];
  out << YAML::EndSeq;
}

std::string kitti_line(const est::Isometry3& T) {
  const sim::KittiMatrix3x4 m = sim::kitti_from_isometry(T);
  std::ostringstream s;
  s.precision(12);
  for (std::size_t i = 0; i < m.size(); ++i) s << (i ? " " : "") << m[i];
  return s.str();
}

void put_transform(YAML::Emitter& out, const char* key, const est::Isometry3& T) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  put_vector(out, "translation_m", T.translation());
  const Eigen::Quaterniond q(T.linear());
  put_vector(out, "quaternion_xyzw", q.coeffs());
  out << YAML::Key << "rotation_matrix" << YAML::Value << YAML::BeginSeq;
  for (int r = 0; r < 3; ++r) {
    out << YAML::Flow << YAML::BeginSeq << T.linear()(r, 0) << T.linear()(r, 1) << T.linear()(r, 2) << YAML::EndSeq;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "kitti_Tr" << YAML::Value << kitti_line(T);
  out << YAML::EndMap;
}

void put_difference(YAML::Emitter& out, const char* key, const est::Isometry3& T, const est::Isometry3& T_ref) {
  const est::calib::Vector6 d = est::calib::extrinsic_difference(T, T_ref);
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  put_vector(out, "translation_m", d.head<3>());
  put_vector(out, "rotation_deg", d.tail<3>() * kRadToDeg);
  out << YAML::EndMap;
}

}  // namespace

std::optional<est::Isometry3> read_recorded_extrinsic_truth(const std::string& sequence_dir, double t_s) {
  const std::string path = sequence_dir + "/extrinsic_truth.csv";
  std::ifstream f(path);
  if (!f) return std::nullopt;
  std::string line;
  std::getline(f, line);  // header t_s,tx,ty,tz,qx,qy,qz,qw
  std::optional<est::Isometry3> best;
  double best_dt = std::numeric_limits<double>::infinity();
  int line_no = 1;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    double v[8];
    for (double& x : v) {
      if (!(s >> x)) throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected 8 numbers");
    }
    const double dt = std::abs(v[0] - t_s);
    if (dt < best_dt) {
      best_dt = dt;
      best = est::make_isometry(Eigen::Vector3d(v[1], v[2], v[3]), Eigen::Quaterniond(v[7], v[4], v[5], v[6]));
    }
  }
  return best;
}

void write_extrinsic_yaml(const std::string& path, const CalibrationReport& report) {
  const CalibrationInputs& in = *report.inputs;
  const est::calib::MutualInformationResult& r = report.result;
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::Comment("deckloc calibrate: camera-lidar extrinsic T_camera_lidar (maps lidar points into the "
                       "left camera's optical frame) by mutual information (paper eqs. 2-7)")
      << YAML::Newline;
  out << YAML::BeginMap;
  out << YAML::Key << "sequence" << YAML::Value << report.sequence_dir;
  out << YAML::Key << "status" << YAML::Value << est::calib::to_string(r.status);
  out << YAML::Key << "message" << YAML::Value << r.message;
  out << YAML::Key << "initial_guess" << YAML::Value << in.initial_guess_source;
  put_transform(out, "T_camera_lidar", r.T_camera_lidar);
  put_transform(out, "initial_T_camera_lidar", in.initial_T_camera_lidar);
  put_difference(out, "change_from_initial", r.T_camera_lidar, in.initial_T_camera_lidar);
  // One standard deviation per axis of [dt, dw] from MI's curvature at the estimate
  // (estimation/calibration/mutual_information_covariance.hpp): an approximation.
  out << YAML::Key << "std_dev" << YAML::Value << YAML::BeginMap;
  const est::calib::Vector6 sd = report.covariance.diagonal().cwiseSqrt();
  put_vector(out, "translation_m", sd.head<3>());
  put_vector(out, "rotation_deg", sd.tail<3>() * kRadToDeg);
  out << YAML::EndMap;
  out << YAML::Key << "mutual_information" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "initial"
      << YAML::Value << r.initial_mutual_information << YAML::Key << "final" << YAML::Value << r.mutual_information
      << YAML::EndMap;
  out << YAML::Key << "points_in_view" << YAML::Value << r.points_used;
  out << YAML::Key << "evaluations" << YAML::Value << r.evaluations;
  out << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "fx"
      << YAML::Value << in.intrinsics.fx << YAML::Key << "fy" << YAML::Value << in.intrinsics.fy << YAML::Key << "cx"
      << YAML::Value << in.intrinsics.cx << YAML::Key << "cy" << YAML::Value << in.intrinsics.cy << YAML::EndMap;
  out << YAML::Key << "frames" << YAML::Value << YAML::BeginSeq;
  for (const CalibrationFrameSource& s : in.sources) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "scan" << YAML::Value << s.scan_file << YAML::Key << "image"
        << YAML::Value << s.image_file << YAML::Key << "image_offset_s" << YAML::Value << s.image_offset_s
        << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (report.recorded_truth) {
    // Evaluation against the simulator's recorded truth (not an input of the estimate).
    put_difference(out, "error_against_recorded_truth", r.T_camera_lidar, *report.recorded_truth);
    put_difference(out, "initial_error_against_recorded_truth", in.initial_T_camera_lidar, *report.recorded_truth);
  }
  out << YAML::EndMap;
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << out.c_str() << "\n";
  if (!f) throw std::runtime_error(path + ": write failed");
}

void write_overlay_png(const std::string& path, const est::calib::CalibrationFrame& frame,
                       const est::calib::PinholeIntrinsics& K, const est::Isometry3& T_camera_lidar,
                       double min_depth_m) {
  cv::Mat canvas;
  cv::cvtColor(frame.gray, canvas, cv::COLOR_GRAY2BGR);
  // Intensity stretched over the frame's observed range (as MI's histogram does), then a colour map.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& p : frame.points) {
    lo = std::min(lo, p.intensity);
    hi = std::max(hi, p.intensity);
  }
  const double scale = hi > lo ? 255.0 / (hi - lo) : 0.0;
  cv::Mat levels(1, 256, CV_8UC1), colours;
  for (int i = 0; i < 256; ++i) levels.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  cv::applyColorMap(levels, colours, cv::COLORMAP_JET);
  const int radius = std::max(1, static_cast<int>(std::lround(static_cast<double>(canvas.cols) / kOverlayReferenceWidthPx)));
  for (const auto& p : frame.points) {
    const Eigen::Vector3d c = T_camera_lidar * p.p_lidar;
    if (c.z() < min_depth_m) continue;
    const double u = K.fx * c.x() / c.z() + K.cx, v = K.fy * c.y() / c.z() + K.cy;
    if (u < 0 || v < 0 || u >= canvas.cols || v >= canvas.rows) continue;
    const int level = std::clamp(static_cast<int>(std::lround((p.intensity - lo) * scale)), 0, 255);
    const cv::Vec3b col = colours.at<cv::Vec3b>(0, level);
    cv::circle(canvas, cv::Point(static_cast<int>(u), static_cast<int>(v)), radius, cv::Scalar(col[0], col[1], col[2]),
               cv::FILLED);
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, canvas);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error(path + ": cannot write the image");
}

}  // namespace deckloc::app
