#pragma once
// 8-bit gray PNG images of a KITTI sequence (image_0/, image_1/) to and from the HAL's
// preallocated ImageBuffer.
#include <string>

#include "hal/image_buffer.hpp"

namespace deckloc::sim {

struct ImageSize {
  int width = 0, height = 0;
};

// Decodes `path` as 8-bit gray (colour images are converted) into `out`. On failure returns false
// with `error` naming the file: missing, not decodable, or larger than out.capacity() (the size
// and capacity are given). `out` is left empty then.
bool read_gray_png(const std::string& path, hal::ImageBuffer& out, std::string& error);

// Size of the image in `path`; throws std::runtime_error naming the file if it cannot be decoded.
ImageSize read_image_size(const std::string& path);

// Writes `image` as an 8-bit gray PNG; throws std::runtime_error naming the file on failure.
void write_gray_png(const std::string& path, const hal::ImageBuffer& image);

}  // namespace deckloc::sim
