#pragma once
// One camera frame and one lidar sweep of the deck simulator, as the MI calibration's input, with
// the true extrinsic - for the calibration test and its benchmark.
//
// Time alignment: the sweep takes 0.1 s while the aircraft moves (~2 m/s) and shakes, and each
// point is in the lidar frame at its own capture time. The camera frame is the one nearest to the
// middle of the sweep (when the lidar faces forward, into the camera's view), up to 17 ms away
// at 30 Hz - 3 cm of travel. So every point is moved to the lidar frame at the image time with
// the simulator's ground-truth lidar pose: p' = T_D_lidar(t_image)^-1 T_D_lidar(t_point) p. Only
// the test does this; the library takes points already expressed at the image time. The true
// extrinsic is then T_camera_lidar(t_image), mount vibration included.
// The image and the sweep are the ones the sim backend would deliver (same renderer, same seeds).
#include <cmath>
#include <string>
#include <vector>

#include "estimation/calibration/calibration_frame.hpp"
#include "firmware_app/config/config_loader.hpp"
#include "firmware_app/service/backend_factory.hpp"
#include "hal/image_buffer.hpp"
#include "sim_hal/sensors/spinning_lidar.hpp"
#include "sim_hal/sensors/stereo_renderer.hpp"
#include "sim_hal/sim_backend/sim_devices.hpp"
#include "sim_hal/sim_backend/sim_world_state.hpp"

namespace deckloc::test {

struct SimCalibrationFrame {
  est::calib::CalibrationFrame frame;
  est::calib::PinholeIntrinsics intrinsics;
  Eigen::Isometry3d true_T_camera_lidar = Eigen::Isometry3d::Identity();
  double image_time_s = 0.0;
  double max_time_to_image_s = 0.0;  // largest |t_point - t_image| among the points in view
};

// Sweep `sweep_index` of `scenario` (a file in config/scenarios/) with `overrides` (--set style).
inline SimCalibrationFrame simulated_calibration_frame(const std::string& scenario, int sweep_index,
                                                       const std::vector<std::string>& overrides) {
  const app::ServiceConfig cfg =
      app::load_config(std::string(DECKLOC_SOURCE_DIR) + "/config/scenarios/" + scenario + ".yaml", overrides);
  const sim::SimWorldState state(app::sim_scenario_of(cfg));
  const sim::SimScenario& sc = state.scenario();

  const double sweep_start_s = to_seconds(sim::sample_time_ns(static_cast<std::uint64_t>(sweep_index), sc.lidar.rate_hz));
  const double mid_sweep_s = sweep_start_s + 0.5 * sc.lidar.sweep_duration_s();
  const auto camera_frame = static_cast<std::uint64_t>(std::lround(mid_sweep_s * sc.camera.rate_hz));
  SimCalibrationFrame out;
  out.image_time_s = to_seconds(sim::sample_time_ns(camera_frame, sc.camera.rate_hz));

  const std::size_t pixels = static_cast<std::size_t>(sc.camera.width_px) * static_cast<std::size_t>(sc.camera.height_px);
  hal::ImageBuffer left(pixels), right(pixels);
  left.resize(sc.camera.width_px, sc.camera.height_px);
  right.resize(sc.camera.width_px, sc.camera.height_px);
  sim::StereoRenderer renderer(sc.camera);
  renderer.render(state.world(), state.sea_at(out.image_time_s), state.T_D_camera(out.image_time_s),
                  state.lighting_at(out.image_time_s),
                  state.sample_seed(static_cast<std::uint64_t>(sim::SeedStream::kCamera), camera_frame), left, right);
  out.frame.gray = cv::Mat(sc.camera.height_px, sc.camera.width_px, CV_8UC1, left.data()).clone();
  out.intrinsics = {sc.camera.fx(), sc.camera.fy(), sc.camera.cx_px, sc.camera.cy_px};

  hal::LidarScan scan;
  scan.reserve(sc.lidar.max_points());
  sim::SpinningLidar lidar(sc.lidar);
  sim::MaterialTextures textures;  // as the simulator's lidar device: reflectivity follows the albedo pattern
  textures.update(state.world().materials());
  lidar.scan(state.world(), state.sea_at(sweep_start_s), sweep_start_s,
             [&state](double t) { return state.T_D_lidar(t); },
             state.sample_seed(static_cast<std::uint64_t>(sim::SeedStream::kLidar),
                               static_cast<std::uint64_t>(sweep_index)),
             scan, &textures);

  out.true_T_camera_lidar = state.T_camera_lidar(out.image_time_s);
  const Eigen::Isometry3d T_lidar_at_image_D = state.T_D_lidar(out.image_time_s).inverse();
  for (const hal::LidarPoint& p : scan) {
    const double t_point = sweep_start_s + p.time_offset_s;
    const Eigen::Vector3d p_lidar_at_image =
        T_lidar_at_image_D * state.T_D_lidar(t_point) * Eigen::Vector3d(p.x, p.y, p.z);
    out.frame.points.push_back({p_lidar_at_image, p.intensity});
    const Eigen::Vector3d pc = out.true_T_camera_lidar * p_lidar_at_image;
    if (pc.z() > 0.0 && std::abs(pc.x() / pc.z()) * out.intrinsics.fx < out.intrinsics.cx) {
      out.max_time_to_image_s = std::max(out.max_time_to_image_s, std::abs(t_point - out.image_time_s));
    }
  }
  return out;
}

}  // namespace deckloc::test
