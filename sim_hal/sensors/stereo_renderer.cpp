#include "sim_hal/sensors/stereo_renderer.hpp"

#include <stdexcept>

#include "sim_hal/sensors/row_parallel.hpp"
#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim {

namespace {
enum CameraStream : std::uint64_t { kLeftStream = 0, kRightStream = 1 };
}  // namespace

StereoRenderer::StereoRenderer(const StereoCameraModel& camera, const StereoRendererConfig& config)
    : camera_(camera), config_(config), textures_(config.textures), sensor_(config.sensor) {
  camera_.validate();
  if (config_.threads < 1) throw std::invalid_argument("StereoRenderer: threads < 1");
  if (config_.tracer.cast_block_px < 1) throw std::invalid_argument("StereoRenderer: cast_block_px < 1");
  const std::size_t pixels = static_cast<std::size_t>(camera_.width_px) * camera_.height_px;
  radiance_left_.resize(pixels);
  radiance_right_.resize(pixels);
  scratch_.resize(static_cast<std::size_t>(config_.threads));
  for (TraceScratch& s : scratch_) s.reserve(camera_.width_px, config_.tracer.cast_block_px);
}

void StereoRenderer::render(const DeckWorld& world, const SeaSurface& sea,
                            const Eigen::Isometry3d& T_D_left, const SceneLighting& lighting,
                            std::uint64_t frame_seed, hal::ImageBuffer& left,
                            hal::ImageBuffer& right) {
  const int width = camera_.width_px, height = camera_.height_px;
  if (!left.resize(width, height) || !right.resize(width, height)) {
    throw std::invalid_argument("StereoRenderer: image buffer capacity below the camera size");
  }
  textures_.update(world.materials());
  const SurfaceShader shader(lighting, config_.shading);
  const RadianceTracer tracer_left(world, sea, camera_, T_D_left, textures_, shader, config_.tracer);
  const RadianceTracer tracer_right(world, sea, camera_, T_D_left * camera_.T_left_right(),
                                    textures_, shader, config_.tracer);

  // Pass 1: radiance of both images, and its sum for the auto exposure.
  std::vector<TraceStats> thread_stats(scratch_.size());
  std::vector<double> thread_sums(scratch_.size(), 0.0);
  for_row_chunks(height, config_.threads, config_.tracer.cast_block_px,
                 [&](int t, int begin, int end) {
                   const auto i = static_cast<std::size_t>(t);
                   thread_stats[i].add(tracer_left.trace_rows(begin, end, scratch_[i], radiance_left_.data()));
                   thread_stats[i].add(tracer_right.trace_rows(begin, end, scratch_[i], radiance_right_.data()));
                   const std::size_t from = static_cast<std::size_t>(begin) * width;
                   const std::size_t to = static_cast<std::size_t>(end) * width;
                   double sum = 0.0;
                   for (std::size_t p = from; p < to; ++p) sum += radiance_left_[p] + radiance_right_[p];
                   thread_sums[i] = sum;
                 });
  stats_ = {};
  double sum = 0.0;
  for (std::size_t i = 0; i < scratch_.size(); ++i) {
    stats_.trace.add(thread_stats[i]);
    sum += thread_sums[i];
  }
  stats_.gain = ImageSensor::gain(lighting.exposure, sum / (2.0 * width * height));

  // Pass 2: expose, add noise, quantise.
  for_row_chunks(height, config_.threads, 1, [&](int, int begin, int end) {
    for (int y = begin; y < end; ++y) {
      const std::size_t offset = static_cast<std::size_t>(y) * width;
      const auto row = static_cast<std::uint64_t>(y);
      sensor_.expose_row(radiance_left_.data() + offset, width, stats_.gain,
                         derive_seed(frame_seed, 2 * row + kLeftStream), left.row(y));
      sensor_.expose_row(radiance_right_.data() + offset, width, stats_.gain,
                         derive_seed(frame_seed, 2 * row + kRightStream), right.row(y));
    }
  });
}

}  // namespace deckloc::sim
