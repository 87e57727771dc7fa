// The bench's own renderer: per-pixel shading in linear HDR radiance on the EGL context.

#pragma once

#include <memory>

#include "sim/egl_context.h"
#include "sim/radiance.h"
#include "sim/sky.h"
#include "sim/stereo_renderer.h"
#include "sim/world.h"

namespace vtrb::sim {

/// Renders the stereo camera's view of a World as scene radiance (sim/radiance.h: linear RGB,
/// cd/m^2 per channel) with OpenGL 3.3 core shaders, headless on EGL (Mesa llvmpipe or a GPU).
///
/// Geometry and poses come from MuJoCo (the model's geoms, meshes and heightfields; the robot's
/// geoms, the cameras and the headlights from mjData). Per pixel:
/// - materials: the texture's albedo (sRGB-decoded) times the material's colour, with the normal
///   and height maps of the texture's relief (scenes::MakeSurface, same seed as the albedo) and its
///   roughness; GGX specular on a dielectric (F0 0.04);
/// - the sun: a directional light of the Sky's direct normal illuminance, shadowed through a
///   shadow map (filtered: bilinear percentage-closer; 3.9 cm texels over the near 40 m, a second
///   map of 31 cm texels over 160 m beyond; the static geometry's depth redrawn only when a map's
///   view moves) and self-shadowed by the relief (its horizon maps, sim/relief_horizon.h);
/// - the sky: Preetham's analytic sky (sim/sky.h) as the background and, through its irradiance
///   in spherical harmonics, as the ambient light by the shading normal's direction;
/// - headlights and street lamps: spotlights with a luminous intensity in candela, a cone and
///   inverse-square fall-off;
/// - fog: exponential extinction of the surface's light with in-scattered sun, sky and
///   headlight beams (single scattering, Henyey-Greenstein phase).
class HdrRenderer {
 public:
  struct Config {
    bool depth = false;                 ///< also give the left eye's depth along the optical axis
    int shadow_map_px = 1024;           ///< sun shadow map resolution (3.9 cm texels over 40 m)
    double shadow_half_width_m = 20.0;  ///< the shadow map's square, centred ahead of the camera
    double shadow_ahead_m = 8.0;        ///< how far ahead of the camera its centre lies
    /// The far shadow map's square, centred 10 m short of its half-width ahead; beyond it, the sun
    /// is not shadowed. 512 px: 31 cm texels over 160 m.
    double far_shadow_half_width_m = 80.0;
    int far_shadow_map_px = 512;
    double headlight_intensity_cd = 2500.0;    ///< each headlight on its axis
    double street_lamp_intensity_cd = 3000.0;  ///< each street lamp, straight down
    double street_lamp_cutoff_deg = 70.0;      ///< half-angle of the lamps' cone
    double fog_asymmetry = 0.75;  ///< Henyey-Greenstein g of fog droplets (forward scattering)
    Sky::Config sky;
  };

  /// Compiles the shaders and uploads the world's geometry, textures and relief maps. Throws
  /// std::runtime_error when no OpenGL 3.3 context can be made or a shader does not compile.
  HdrRenderer(const World& world, const Config& config);
  ~HdrRenderer();
  HdrRenderer(const HdrRenderer&) = delete;
  HdrRenderer& operator=(const HdrRenderer&) = delete;

  /// Both eyes' radiance at the world's current state and time, lit by `lighting`.
  RadianceFrame Render(const World& world, const Lighting& lighting);

  /// The sun's direct normal illuminance at the scene in the last frame (through the fog layer),
  /// linear RGB lux; 0 with the sun down.
  const std::array<float, 3>& last_sun_illuminance_lux() const;

  const EglContext& egl() const { return egl_; }
  const Config& config() const { return config_; }

 private:
  struct Impl;
  struct Spot;
  struct FrameLight;
  class Program;

  /// The sky, sun, fog and spotlights of a frame seen from `eye` (world frame).
  FrameLight LightOf(const World& world, const Lighting& lighting, const Eigen::Vector3d& eye);
  void SetLightUniforms(Program& program, const FrameLight& light, const Eigen::Vector3d& eye);
  /// The sun's two shadow maps around the view of the camera at R_world_camera, eye.
  void RenderShadowMaps(const mjData_* data, const FrameLight& light,
                        const Eigen::Matrix3d& R_world_camera, const Eigen::Vector3d& eye);
  /// One eye's radiance (and depth along its axis when `depth` is given).
  void RenderEye(const World& world, const FrameLight& light, const Eigen::Matrix3d& R_world_camera,
                 const Eigen::Vector3d& eye, RadianceImage& image, robot::DepthImage* depth);
  double ShadowHalfWidth(int cascade) const;
  int ShadowMapPx(int cascade) const;

  EglContext egl_;
  Config config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtrb::sim
