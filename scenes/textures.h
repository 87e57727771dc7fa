#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "robot/stereo_frame.h"

namespace vtrb::scenes {

/// Kinds of procedural surface texture. Each is tileable and rich in corners and blobs at several
/// scales, so that stereo matching and feature detectors find texture on it.
enum class TextureKind {
  kGrass,
  kDirt,
  kGravel,
  kAsphalt,
  kConcrete,
  kBrick,
  kBark,
  kFoliage,
  kMetal,
  kFacade,  ///< a building's wall with a grid of windows
  kStone,   ///< weathered rock
  kPaint,   ///< worn road paint, near white (tinted by its material)
};

/// All kinds, in declaration order.
const std::vector<TextureKind>& AllTextureKinds();
/// Lower-case name of a kind ("grass", ...).
std::string_view TextureName(TextureKind kind);
/// The kind named `name`, if any.
std::optional<TextureKind> TextureFromName(std::string_view name);

/// Generates a seamless (tileable) square texture of `size_px` pixels. Pure function of its
/// arguments: the same inputs give the same bytes on every machine (integer hashing, no library
/// RNG).
robot::RgbImage MakeTexture(TextureKind kind, int size_px, std::uint64_t seed);

}  // namespace vtrb::scenes
