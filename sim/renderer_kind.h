// Which renderer makes the simulated camera's light (a small header for configs).

#pragma once

#include <string>
#include <string_view>

namespace vtrb::sim {

/// Which renderer makes the camera's light.
enum class RendererKind {
  kHdr,     ///< the bench's own: per-pixel linear HDR radiance, then the radiometric camera
  kMujoco,  ///< MuJoCo's fixed-function renderer (8-bit, per-vertex light), then CameraEffects
};

/// The renderer runs, comparisons, datasets, `render` and `bench` use unless told otherwise.
inline constexpr RendererKind kDefaultRenderer = RendererKind::kHdr;

/// "hdr" or "mujoco".
std::string_view RendererName(RendererKind kind);
/// Parses "hdr" or "mujoco"; throws vtrb::InputError naming `what` otherwise.
RendererKind ParseRendererKind(std::string_view text, const std::string& what);

/// The names of the config archives (config/yaml_archive.h, NamedEnum).
inline std::string_view EnumName(RendererKind kind) { return RendererName(kind); }
bool EnumFromName(std::string_view text, RendererKind& kind);
inline std::string_view EnumNames(RendererKind) { return "hdr or mujoco"; }

}  // namespace vtrb::sim
