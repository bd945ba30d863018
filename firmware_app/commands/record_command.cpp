#include "firmware_app/commands/record_command.hpp"

#include <fstream>
#include <iomanip>
#include <optional>

#include "firmware_app/commands/run_arguments.hpp"
#include "firmware_app/commands/stop_signals.hpp"
#include "firmware_app/config/transform_config.hpp"
#include "firmware_app/service/backend_factory.hpp"
#include "sim_hal/replay/kitti_writer.hpp"
#include "sim_hal/sim_backend/sim_backend.hpp"

namespace deckloc::app {
namespace {

constexpr const char* kUsage =
    "usage: deckloc record --config FILE [--set key.path=value]... --out DIR";
constexpr double kProgressEveryS = 1.0;  // data seconds between progress-line updates

enum class Stream { kCamera, kLidar, kImu, kGroundTruth };

struct Recorder {
  hal::Backend& backend;
  sim::KittiWriter& writer;
  std::ofstream* extrinsic_csv;  // simulator only
  const sim::SimBackend* sim;
  hal::StereoFrame frame;
  hal::LidarScan scan;
  std::uint64_t errors = 0;

  hal::SampleSource* source(Stream s) {
    switch (s) {
      case Stream::kCamera: return backend.stereo_camera();
      case Stream::kLidar: return backend.lidar();
      case Stream::kImu: return backend.imu();
      case Stream::kGroundTruth: return backend.ground_truth();
    }
    return nullptr;
  }

  std::optional<std::pair<Stream, TimeNs>> next() {
    std::optional<std::pair<Stream, TimeNs>> best;
    for (Stream s : {Stream::kCamera, Stream::kLidar, Stream::kImu, Stream::kGroundTruth}) {
      hal::SampleSource* src = source(s);
      const std::optional<TimeNs> t = src ? src->next_available_time() : std::nullopt;
      if (t && (!best || *t < best->second)) best = std::make_pair(s, *t);
    }
    return best;
  }

  void record(Stream s, std::ostream& err) {
    hal::ReadStatus st = hal::ReadStatus::kOk;
    switch (s) {
      case Stream::kCamera:
        st = backend.stereo_camera()->read(frame);
        if (st == hal::ReadStatus::kOk) writer.write_stereo_frame(frame);
        break;
      case Stream::kLidar:
        st = backend.lidar()->read(scan);
        if (st == hal::ReadStatus::kOk) writer.write_lidar_scan(scan);
        break;
      case Stream::kImu: {
        hal::ImuSample imu;
        st = backend.imu()->read(imu);
        if (st == hal::ReadStatus::kOk) writer.write_imu_sample(imu);
        break;
      }
      case Stream::kGroundTruth: {
        hal::PoseStamped gt;
        st = backend.ground_truth()->read(gt);
        if (st == hal::ReadStatus::kOk) {
          writer.write_ground_truth(gt);
          if (extrinsic_csv != nullptr) write_true_extrinsic(gt.stamp);
        }
        break;
      }
    }
    if (st == hal::ReadStatus::kError) {
      ++errors;
      err << "\ndeckloc record: warning: " << source(s)->error() << "\n";
    }
  }

  void write_true_extrinsic(TimeNs t) {
    const hal::Pose3 T = sim->true_T_camera_lidar(t);
    *extrinsic_csv << to_seconds(t);
    for (double v : T.translation) *extrinsic_csv << ',' << v;
    for (double v : T.quaternion_xyzw) *extrinsic_csv << ',' << v;
    *extrinsic_csv << '\n';
  }
};

std::ofstream open_csv(const std::string& path, const char* header) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << std::setprecision(12) << header << '\n';
  return f;
}

}  // namespace

int run_record_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const CommandStart start = start_config_command("record", kUsage, args, err);
  if (!start.ok()) return start.exit_code;
  const RunArguments& a = start.arguments;
  const ServiceConfig& cfg = start.config;
  try {
    std::unique_ptr<hal::Backend> backend = open_backend(cfg);
    sim::KittiWriterOptions wo;
    wo.out_dir = a.out_dir;
    wo.T_body_camera = to_pose(cfg.sensors.camera.T_body_camera);
    sim::KittiWriter writer(wo, backend->rig());
    const auto* sim_backend = dynamic_cast<const sim::SimBackend*>(backend.get());
    std::optional<std::ofstream> extrinsic_csv;
    if (sim_backend != nullptr) {
      extrinsic_csv = open_csv(a.out_dir + "/extrinsic_truth.csv", "t_s,tx,ty,tz,qx,qy,qz,qw");
      *extrinsic_csv << std::setprecision(17);  // exact: calibration is judged against it
    }
    Recorder r{*backend, writer, extrinsic_csv ? &*extrinsic_csv : nullptr, sim_backend,
               {}, {}, 0};
    const auto pixels = static_cast<std::size_t>(cfg.sensors.camera.max_width) *
                        static_cast<std::size_t>(cfg.sensors.camera.max_height);
    r.frame.left = hal::ImageBuffer(pixels);
    r.frame.right = hal::ImageBuffer(pixels);
    r.scan.reserve(static_cast<std::size_t>(cfg.sensors.lidar.max_points));

    const std::atomic<bool>& stop = install_stop_signal_handlers();
    const double total_s = sim_backend ? sim_backend->duration_s() : 0.0;
    std::optional<TimeNs> first;
    double next_progress = 0.0;
    while (!stop.load()) {
      const auto due = r.next();
      if (!due) break;
      if (!first) first = due->second;
      const double t = to_seconds(due->second - *first);
      if (cfg.loop.max_duration_s > 0 && t > cfg.loop.max_duration_s) break;
      r.record(due->first, err);
      if (t >= next_progress) {
        out << "\rrecording " << a.out_dir << ": " << std::fixed << std::setprecision(1) << t
            << (total_s > 0 ? " / " + std::to_string(static_cast<int>(total_s)) : std::string())
            << " s" << std::flush;
        next_progress = t + kProgressEveryS;
      }
    }
    writer.finish();
    out << "\nrecorded into " << a.out_dir << (stop.load() ? " (stopped early)" : "") << "; "
        << r.errors << " read errors\n";
    return r.errors == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    err << "\ndeckloc record: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace deckloc::app
