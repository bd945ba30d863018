#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace deckloc::hal {

// An 8-bit gray image whose storage is allocated once, at start-up, for the largest image the
// configuration allows. Filling it never allocates: a frame larger than the capacity is refused.
class ImageBuffer {
 public:
  ImageBuffer() = default;
  explicit ImageBuffer(std::size_t capacity_pixels) : pixels_(capacity_pixels) {}

  std::size_t capacity() const { return pixels_.size(); }
  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return width_ == 0 || height_ == 0; }

  // Sets the logical size; returns false (and leaves the image empty) if it does not fit.
  bool resize(int width, int height) {
    const std::size_t need = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    if (width < 0 || height < 0 || need > pixels_.size()) {
      width_ = height_ = 0;
      return false;
    }
    width_ = width;
    height_ = height;
    return true;
  }
  void clear() { width_ = height_ = 0; }

  std::uint8_t* data() { return pixels_.data(); }
  const std::uint8_t* data() const { return pixels_.data(); }
  std::uint8_t* row(int y) { return pixels_.data() + static_cast<std::size_t>(y) * width_; }
  const std::uint8_t* row(int y) const {
    return pixels_.data() + static_cast<std::size_t>(y) * width_;
  }

 private:
  std::vector<std::uint8_t> pixels_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace deckloc::hal
