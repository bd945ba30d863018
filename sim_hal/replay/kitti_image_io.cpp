#include "sim_hal/replay/kitti_image_io.hpp"

#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace deckloc::sim {

namespace {

// imread() of a missing file returns an empty image like a corrupt one does; checking first
// lets the message say which it was.
cv::Mat decode_gray(const std::string& path, std::string& error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    error = path + ": image file does not exist";
    return {};
  }
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    error = path + ": cannot decode image (" + e.what() + ")";
    return {};
  }
  if (image.empty() || image.type() != CV_8UC1) {
    error = path + ": cannot decode image as 8-bit gray (corrupt or not an image?)";
    return {};
  }
  return image;
}

}  // namespace

bool read_gray_png(const std::string& path, hal::ImageBuffer& out, std::string& error) {
  out.clear();
  // OpenCV allocates the decoded image; the caller's buffer itself is never reallocated.
  const cv::Mat image = decode_gray(path, error);
  if (image.empty()) return false;
  if (!out.resize(image.cols, image.rows)) {
    error = path + ": image " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
            " (" + std::to_string(image.total()) + " px) exceeds the buffer capacity of " +
            std::to_string(out.capacity()) + " px";
    return false;
  }
  const std::size_t row_bytes = static_cast<std::size_t>(image.cols);
  for (int y = 0; y < image.rows; ++y)
    std::memcpy(out.row(y), image.ptr<std::uint8_t>(y), row_bytes);
  return true;
}

ImageSize read_image_size(const std::string& path) {
  std::string error;
  const cv::Mat image = decode_gray(path, error);
  if (image.empty()) throw std::runtime_error(error);
  return {image.cols, image.rows};
}

void write_gray_png(const std::string& path, const hal::ImageBuffer& image) {
  if (image.empty()) throw std::runtime_error(path + ": refusing to write an empty image");
  // A header over the buffer's pixels: no copy. imwrite takes a const Mat, so the cast is safe.
  const cv::Mat view(image.height(), image.width(), CV_8UC1,
                     const_cast<std::uint8_t*>(image.data()));
  bool written = false;
  try {
    written = cv::imwrite(path, view);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write image (" + e.what() + ")");
  }
  if (!written) throw std::runtime_error(path + ": cannot write image");
}

}  // namespace deckloc::sim
