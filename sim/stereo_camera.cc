#include "sim/stereo_camera.h"

#include <chrono>
#include <optional>

#include "robot/util/input_error.h"
#include "sim/camera_effects.h"
#include "sim/hdr_renderer.h"
#include "sim/radiometric_camera.h"

namespace vtrb::sim {
namespace {

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

std::string_view RendererName(RendererKind kind) {
  return kind == RendererKind::kHdr ? "hdr" : "mujoco";
}

bool EnumFromName(std::string_view text, RendererKind& kind) {
  if (text != "hdr" && text != "mujoco") return false;
  kind = text == "hdr" ? RendererKind::kHdr : RendererKind::kMujoco;
  return true;
}

RendererKind ParseRendererKind(std::string_view text, const std::string& what) {
  RendererKind kind{};
  if (EnumFromName(text, kind)) return kind;
  throw InputError(what + ": '" + std::string(text) + "' is not a renderer (hdr or mujoco)");
}

struct StereoCamera::Impl {
  // kHdr
  std::optional<HdrRenderer> hdr;
  std::optional<RadiometricCamera> radiometric;
  // kMujoco
  std::optional<StereoRenderer> mujoco;
  std::optional<CameraEffects> effects;
};

StereoCamera::StereoCamera(const World& world, const Config& config)
    : config_(config), impl_(std::make_unique<Impl>()), rig_(world.rig()) {
  if (config.renderer == RendererKind::kHdr) {
    HdrRenderer::Config renderer;
    renderer.depth = config.depth;
    impl_->hdr.emplace(world, renderer);
  } else {
    StereoRenderer::Config renderer;
    renderer.depth = config.depth;
    impl_->mujoco.emplace(world, renderer);
  }
  Restart(config.noise_seed);
}

void StereoCamera::Restart(std::uint64_t noise_seed) {
  config_.noise_seed = noise_seed;
  if (config_.renderer == RendererKind::kHdr) {
    RadiometricCamera::Config camera;
    camera.sensor.seed = noise_seed;
    camera.sensor.noise = camera.optics.flare = config_.effects;
    impl_->radiometric.emplace(camera, rig_);
  } else {
    CameraEffects::Config effects;
    effects.noise.seed = noise_seed;
    effects.flare.enabled = effects.exposure.enabled = effects.noise.enabled = config_.effects;
    impl_->effects.emplace(effects);
  }
}

StereoCamera::~StereoCamera() = default;

robot::StereoFrame StereoCamera::Capture(const World& world, const Lighting& lighting) {
  return Capture(world, lighting, world.t_ns());
}

robot::StereoFrame StereoCamera::Capture(const World& world, const Lighting& lighting,
                                         std::int64_t t_ns) {
  Impl& r = *impl_;
  auto start = std::chrono::steady_clock::now();
  if (config_.renderer == RendererKind::kHdr) {
    // Radiance, then the sun as each eye sees it, then the camera.
    RadianceFrame radiance = r.hdr->Render(world, lighting);
    radiance.t_ns = t_ns;
    timing_.render_ms = MillisecondsSince(start);
    start = std::chrono::steady_clock::now();
    const std::array<SunInImage, 2> located = LocateSunInEyes(world, lighting);
    std::array<SunInEye, 2> sun;
    for (int eye = 0; eye < 2; ++eye) {
      sun[eye] = {.visible = located[eye].visible,
                  .u = located[eye].u,
                  .v = located[eye].v,
                  .off_axis_deg = located[eye].off_axis_deg,
                  .illuminance_lux = r.hdr->last_sun_illuminance_lux()};
    }
    robot::StereoFrame frame = r.radiometric->Capture(radiance, sun);
    timing_.camera_ms = MillisecondsSince(start);
    return frame;
  }
  robot::StereoFrame frame = r.mujoco->Render(world, lighting);
  frame.t_ns = t_ns;
  timing_.render_ms = MillisecondsSince(start);
  start = std::chrono::steady_clock::now();
  r.effects->Apply(LocateSunInEyes(world, lighting), frame);
  timing_.camera_ms = MillisecondsSince(start);
  return frame;
}

void StereoCamera::Reset() {
  if (impl_->radiometric) impl_->radiometric->Reset();
  if (impl_->effects) impl_->effects->Reset();
}

const std::string& StereoCamera::gl_renderer() const {
  return impl_->hdr ? impl_->hdr->egl().renderer() : impl_->mujoco->egl().renderer();
}

double StereoCamera::exposure_time_s() const {
  return impl_->radiometric ? impl_->radiometric->exposure_time_s() : 0.0;
}

double StereoCamera::gain() const {
  return impl_->radiometric ? impl_->radiometric->gain() : impl_->effects->gain();
}

}  // namespace vtrb::sim
