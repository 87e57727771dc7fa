#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "robot/stereo_frame.h"

namespace vtrb::scenarios {

/// Writes an RGB image as PNG, atomically. Throws std::runtime_error naming the path on failure.
void WritePng(const std::filesystem::path& path, const robot::RgbImage& image);

/// A labelled tile for a contact sheet.
struct ContactTile {
  const robot::RgbImage* image = nullptr;
  std::string label;  ///< drawn in the bottom-right corner, light text on a dark box
};

/// Lays tiles out in rows of `columns`, each scaled to `tile_width` pixels wide.
robot::RgbImage MakeContactSheet(const std::vector<ContactTile>& tiles, int columns,
                                 int tile_width);

}  // namespace vtrb::scenarios
