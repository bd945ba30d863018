#include "sim_hal/sensors/stereo_renderer.hpp"

#include <algorithm>
#include <stdexcept>

#include "sim_hal/sensors/row_parallel.hpp"
#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim {

namespace {
enum CameraStream : std::uint64_t { kLeftStream = 0, kRightStream = 1 };
// Radiance histogram for the clip-aware exposure: kHistogramBins bins over [0, kHistogramMax).
constexpr int kHistogramBins = 1024;
constexpr double kHistogramMax = 4.0;
// Rows are traced in chunks of this many block rows, dealt to the threads in turn (each chunk
// casts its top corner row again: 1 / kChunkBlockRows more corner casts).
constexpr int kChunkBlockRows = 8;

// The radiance that `fraction` of the counted pixels exceed (upper bin edge, conservative).
double radiance_exceeded_by(const std::vector<std::uint64_t>& histogram, double fraction) {
  std::uint64_t total = 0;
  for (std::uint64_t n : histogram) total += n;
  const auto allowed = static_cast<std::uint64_t>(fraction * static_cast<double>(total));
  std::uint64_t above = 0;
  for (int b = kHistogramBins - 1; b >= 0; --b) {
    above += histogram[static_cast<std::size_t>(b)];
    if (above > allowed) return (b + 1) * (kHistogramMax / kHistogramBins);
  }
  return 0.0;
}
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
  histograms_.assign(scratch_.size(), std::vector<std::uint64_t>(kHistogramBins, 0));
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

  // Pass 1: radiance of both images; the sum of the metered (lower) rows and a histogram of all
  // rows for the auto exposure.
  const ExposureConfig& exposure = lighting.exposure;
  const int metered_from = std::clamp(
      static_cast<int>(exposure.metered_from_row_fraction * height), 0, height - 1);
  std::vector<TraceStats> thread_stats(scratch_.size());
  // Per chunk, added in chunk order: the gain is bit-identical whatever the thread count.
  const int chunk_rows = kChunkBlockRows * config_.tracer.cast_block_px;
  std::vector<double> chunk_sums(static_cast<std::size_t>((height + chunk_rows - 1) / chunk_rows), 0.0);
  for (std::vector<std::uint64_t>& h : histograms_) std::fill(h.begin(), h.end(), 0);
  constexpr double kBinsPerRadiance = kHistogramBins / kHistogramMax;
  for_interleaved_row_chunks(height, config_.threads, chunk_rows,
                 [&](int t, int begin, int end) {
                   const auto i = static_cast<std::size_t>(t);
                   thread_stats[i].add(tracer_left.trace_rows(begin, end, scratch_[i], radiance_left_.data()));
                   thread_stats[i].add(tracer_right.trace_rows(begin, end, scratch_[i], radiance_right_.data()));
                   std::uint64_t* histogram = histograms_[i].data();
                   for (std::size_t p = static_cast<std::size_t>(begin) * width,
                                    to = static_cast<std::size_t>(end) * width; p < to; ++p) {
                     for (float r : {radiance_left_[p], radiance_right_[p]}) {
                       const int bin = static_cast<int>(std::clamp(r * kBinsPerRadiance, 0.0, kHistogramBins - 1.0));
                       ++histogram[bin];
                     }
                   }
                   const std::size_t from = static_cast<std::size_t>(std::max(begin, metered_from)) * width;
                   const std::size_t to = static_cast<std::size_t>(std::max(end, metered_from)) * width;
                   double sum = 0.0;
                   for (std::size_t p = from; p < to; ++p) sum += radiance_left_[p] + radiance_right_[p];
                   chunk_sums[static_cast<std::size_t>(begin / chunk_rows)] = sum;
                 });
  stats_ = {};
  double sum = 0.0;
  for (std::size_t i = 0; i < scratch_.size(); ++i) {
    stats_.trace.add(thread_stats[i]);
    if (i > 0) {
      for (std::size_t b = 0; b < histograms_[0].size(); ++b) histograms_[0][b] += histograms_[i][b];
    }
  }
  for (double chunk_sum : chunk_sums) sum += chunk_sum;
  const double metered_mean = sum / (2.0 * width * (height - metered_from));
  stats_.gain = ImageSensor::gain(exposure, metered_mean,
                                  radiance_exceeded_by(histograms_[0], exposure.highlight_fraction));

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
