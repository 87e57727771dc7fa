#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace vtrb::robot {

/// 8-bit RGB image, row-major, top row first, channels interleaved R, G, B.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height * 3 bytes

  RgbImage() = default;
  RgbImage(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h * 3, 0) {}
  std::uint8_t* Row(int row) { return pixels.data() + static_cast<std::size_t>(row) * width * 3; }
  const std::uint8_t* Row(int row) const {
    return pixels.data() + static_cast<std::size_t>(row) * width * 3;
  }
};

/// Per-pixel depth along the optical axis (z of the camera frame), metres, top row first.
/// Pixels that see nothing (the sky) hold +infinity.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> metres;
};

/// One exposure of the stereo camera: both eyes at the same instant.
struct StereoFrame {
  std::int64_t t_ns = 0;  ///< capture time, nanoseconds of simulated time
  RgbImage left;
  RgbImage right;
  std::optional<DepthImage> left_depth;  ///< ground-truth depth of the left eye, when asked for
};

}  // namespace vtrb::robot
