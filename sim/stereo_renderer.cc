#include "sim/stereo_renderer.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "robot/util/check.h"
#include "sim/mujoco_handles.h"

namespace vtrb::sim {
namespace {

/// Drops from `scene` the geoms outside a cone around the left camera's view (widened for the right
/// eye) that are too far to shadow it: farther than `keep_within_m`, or than 5 m plus four times
/// their size for small ones. Planes and heightfields always stay.
void CullOutsideView(const Pose3& T_world_left, const robot::StereoRig& rig, double keep_within_m,
                     mjvScene& scene) {
  const Eigen::Vector3d eye = T_world_left.translation();
  const Eigen::Vector3d forward = T_world_left.linear().col(2);  // camera z: the optical axis
  const double half_diagonal_px =
      0.5 * std::hypot(static_cast<double>(rig.width()), static_cast<double>(rig.height()));
  const double tan_half_angle = half_diagonal_px / rig.config().focal_px;
  const double margin_m = 1.0;  // the right eye's baseline, and rounding
  int kept = 0;
  for (int i = 0; i < scene.ngeom; ++i) {
    const mjvGeom& geom = scene.geoms[i];
    bool keep = geom.type == mjGEOM_PLANE || geom.type == mjGEOM_HFIELD;
    if (!keep) {
      const double radius = geom.modelrbound > 0
                                ? geom.modelrbound
                                : std::max({geom.size[0], geom.size[1], geom.size[2]});
      const Eigen::Vector3d offset = Eigen::Vector3d(geom.pos[0], geom.pos[1], geom.pos[2]) - eye;
      const double along = offset.dot(forward);
      const double across = (offset - along * forward).norm();
      // Small geoms cast short shadows: they are kept near the camera only (within 5 m plus
      // four times their size, at most keep_within_m).
      const double near_m = std::min(keep_within_m, 5.0 + 4.0 * radius);
      keep = offset.norm() - radius < near_m ||
             (along + radius > 0 && across - radius < along * tan_half_angle + margin_m);
    }
    if (keep) scene.geoms[kept++] = geom;
  }
  scene.ngeom = kept;
}

/// Copies a bottom-up GL read-back into a top-down image.
void FlipRowsInto(const std::vector<std::uint8_t>& bottom_up, robot::RgbImage& image) {
  const std::size_t row_bytes = static_cast<std::size_t>(image.width) * 3;
  for (int row = 0; row < image.height; ++row) {
    std::memcpy(image.Row(row), bottom_up.data() + (image.height - 1 - row) * row_bytes, row_bytes);
  }
}

/// Paints the pixels that saw no geometry (window depth 1, bottom-up rows) with the sky gradient,
/// by the elevation of each pixel's ray, fogged by the length of the ray inside the fog layer.
/// `R_world_camera` maps the vision camera frame to the world.
void PaintSky(const std::vector<float>& depth, const robot::StereoRig& rig,
              const Eigen::Matrix3d& R_world_camera, const Lighting& lighting,
              robot::RgbImage& image) {
  const double fu = rig.fu();
  const double cu = rig.cu();
  const double cv = rig.cv();
  const double fog_depth = lighting.fog_density_per_m * lighting.fog_layer_height_m;
  const bool fog = fog_depth > 0.0;
  for (int row = 0; row < image.height; ++row) {
    const float* z = depth.data() + static_cast<std::size_t>(image.height - 1 - row) * image.width;
    std::uint8_t* out = image.Row(row);
    const double y = (row - cv) / fu;
    for (int col = 0; col < image.width; ++col) {
      if (z[col] < 1.0f) continue;
      // Sine of the ray's elevation, then a gradient that brightens towards the horizon.
      const double x = (col - cu) / fu;
      const double up = R_world_camera(2, 0) * x + R_world_camera(2, 1) * y + R_world_camera(2, 2);
      const double sin_elevation = std::clamp(up / std::sqrt(x * x + y * y + 1.0), 0.0, 1.0);
      const double t = std::sqrt(sin_elevation);
      // Share of the sky's light that comes through the fog layer (optical depth / sin elevation).
      const double clear = fog ? std::exp(-fog_depth / std::max(sin_elevation, 1e-3)) : 1.0;
      for (int k = 0; k < 3; ++k) {
        const double sky =
            lighting.sky_horizon[k] + (lighting.sky_zenith[k] - lighting.sky_horizon[k]) * t;
        const double c = sky * clear + lighting.fog_rgb[k] * (1.0 - clear);
        out[3 * col + k] = static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
      }
    }
  }
}

/// Adds the headlight beams' light scattered by the fog along each pixel's ray, up to the surface
/// it sees (window depth, bottom-up rows; n and f are the clip distances in metres). The lamps are
/// taken to sit at the camera, shining along `beam_camera` (camera frame); the scattered light
/// per metre is density * spot(angle) * attenuation(s) * exp(-density s), from 1.5 m on (the
/// beams start below and ahead of the camera).
void AddHeadlightFogGlow(const std::vector<float>& depth, const robot::StereoRig& rig,
                         const robot::HeadlightConfig& headlight,
                         const Eigen::Vector3d& beam_camera, double density, double glow, double n,
                         double f, robot::RgbImage& image) {
  // Scattered light reaching the camera from a ray of length d, tabulated every 0.25 m.
  constexpr double kStep = 0.25;
  constexpr double kStart = 1.5;
  constexpr int kSteps = 320;  // 80 m; beyond, the beams are spent
  std::array<float, kSteps + 1> along{};
  double sum = 0.0;
  for (int i = 1; i <= kSteps; ++i) {
    const double s = i * kStep;
    if (s > kStart) {
      const double attenuation = 1.0 / (headlight.attenuation[0] + headlight.attenuation[1] * s +
                                        headlight.attenuation[2] * s * s);
      sum += density * attenuation * std::exp(-density * s) * kStep;
    }
    along[i] = static_cast<float>(sum);
  }

  // Per pixel: the beam's spot factor for the ray's direction times the table at its length.
  const double cos_cutoff = std::cos(headlight.cutoff_deg * std::numbers::pi / 180.0);
  std::array<float, 3> colour{};
  for (int k = 0; k < 3; ++k) colour[k] = static_cast<float>(255.0 * glow * headlight.diffuse[k]);
  for (int row = 0; row < image.height; ++row) {
    const float* z = depth.data() + static_cast<std::size_t>(image.height - 1 - row) * image.width;
    std::uint8_t* out = image.Row(row);
    const double y = (row - rig.cv()) / rig.fv();
    for (int col = 0; col < image.width; ++col) {
      const double x = (col - rig.cu()) / rig.fu();
      const double norm = std::sqrt(x * x + y * y + 1.0);
      const double cos_angle = (beam_camera.x() * x + beam_camera.y() * y + beam_camera.z()) / norm;
      if (cos_angle <= cos_cutoff) continue;
      // The beam's spot factor, softened over the last few degrees before the cutoff.
      const double edge = std::clamp((cos_angle - cos_cutoff) / 0.08, 0.0, 1.0);
      const double spot = std::pow(cos_angle, headlight.exponent) * edge * edge;
      const double eye_z = z[col] >= 1.0f ? f : n / (1.0 - z[col] * (1.0 - n / f));
      const int index = static_cast<int>(std::min<double>(kSteps, eye_z * norm / kStep));
      const float light = static_cast<float>(spot) * along[index];
      for (int k = 0; k < 3; ++k) {
        out[3 * col + k] = static_cast<std::uint8_t>(
            std::min(255.0f, out[3 * col + k] + light * colour[k] + 0.5f));
      }
    }
  }
}

/// OpenGL window depth (read back bottom row first) as metres along the optical axis, between the
/// near and far planes `n` and `f`; infinity where nothing was drawn.
robot::DepthImage MetresAlongAxis(const std::vector<float>& window_depth,
                                  const robot::StereoRig& rig, double n, double f) {
  robot::DepthImage depth;
  depth.width = rig.width();
  depth.height = rig.height();
  depth.metres.resize(window_depth.size());
  for (int row = 0; row < rig.height(); ++row) {
    const float* src =
        window_depth.data() + static_cast<std::size_t>(rig.height() - 1 - row) * rig.width();
    float* dst = depth.metres.data() + static_cast<std::size_t>(row) * rig.width();
    for (int col = 0; col < rig.width(); ++col) {
      const double z = src[col];
      dst[col] = z >= 1.0 ? std::numeric_limits<float>::infinity()
                          : static_cast<float>(n / (1.0 - z * (1.0 - n / f)));
    }
  }
  return depth;
}

}  // namespace

struct StereoRenderer::Impl {
  mjvScene scene;
  mjvOption option;
  mjrContext context;
  mjvCamera left_camera;
  mjvCamera right_camera;
  std::vector<std::uint8_t> rgb;
  std::vector<float> depth;
  /// Index in scene.lights of each model light (-1: not in the scene).
  std::vector<int> scene_light_index;

  ~Impl() {
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
  }

  /// The scene's sun, sky light, fog and headlights for `lighting`.
  void SetLights(const World& world, const Lighting& lighting) {
    // Sun: aim its shadow box at the ground ahead of the vehicle, from far along the sun direction.
    mjvLight& sun = scene.lights[scene_light_index[world.sun_light_id()]];
    const Eigen::Vector3d focus =
        world.T_world_vehicle() * Eigen::Vector3d(0.4 * world.config().shadow_half_width_m, 0, 0);
    const Eigen::Vector3d to_sun = lighting.to_sun_world.normalized();
    const Eigen::Vector3d sun_pos = focus + 200.0 * to_sun;
    for (int k = 0; k < 3; ++k) {
      sun.pos[k] = static_cast<float>(sun_pos[k]);
      sun.dir[k] = static_cast<float>(-to_sun[k]);
      sun.diffuse[k] = lighting.sun_diffuse[k];
      sun.specular[k] = lighting.sun_specular[k];
      sun.ambient[k] = 0.0f;
    }
    sun.castshadow = lighting.sun_casts_shadows ? 1 : 0;

    // Sky: a shadowless light from above that carries the ambient light only.
    mjvLight& sky = scene.lights[scene_light_index[world.sky_light_id()]];
    for (int k = 0; k < 3; ++k) {
      sky.ambient[k] = lighting.ambient[k];
      sky.diffuse[k] = 0.0f;
      sky.specular[k] = 0.0f;
    }
    sky.castshadow = 0;

    // Fog: exponential, coloured like the sky near the horizon; set in GL at run time because
    // MuJoCo sends only its linear fog range when the context is made, and keeps the colour in the
    // context (it restores it after the shadow pass).
    const bool fog = lighting.fog_density_per_m > 0.0;
    scene.flags[mjRND_FOG] = fog ? 1 : 0;
    for (int k = 0; k < 3; ++k) context.fogRGBA[k] = lighting.fog_rgb[k];
    context.fogRGBA[3] = 1.0f;
    glFogi(GL_FOG_MODE, GL_EXP);
    glFogf(GL_FOG_DENSITY, static_cast<float>(lighting.fog_density_per_m));
    glFogfv(GL_FOG_COLOR, context.fogRGBA);

    // Headlights: drop them from the scene's light list when off.
    if (!lighting.headlights_on) {
      std::vector<mjvLight> kept;
      for (int i = 0; i < world.model()->nlight; ++i) {
        const int index = scene_light_index[i];
        if (index < 0) continue;
        const auto& ids = world.headlight_ids();
        if (std::find(ids.begin(), ids.end(), i) != ids.end()) continue;
        kept.push_back(scene.lights[index]);
      }
      for (std::size_t i = 0; i < kept.size(); ++i) scene.lights[i] = kept[i];
      scene.nlight = static_cast<int>(kept.size());
    }
  }
};

StereoRenderer::StereoRenderer(const World& world, const Config& config)
    : config_(config), impl_(std::make_unique<Impl>()) {
  const mjModel* m = world.model();
  Impl& r = *impl_;

  // MuJoCo's scene and rendering context, rendering into its off-screen framebuffer.
  mjv_defaultScene(&r.scene);
  mjv_defaultOption(&r.option);
  mjr_defaultContext(&r.context);
  mjv_makeScene(m, &r.scene, m->ngeom + 1000);
  mjr_makeContext(m, &r.context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  if (r.context.currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("MuJoCo could not create its off-screen framebuffer");
  }
  const robot::StereoRig& rig = world.rig();
  if (r.context.offWidth < rig.width() || r.context.offHeight < rig.height()) {
    throw std::runtime_error("off-screen buffer smaller than the camera image");
  }

  // Fixed cameras for both eyes.
  mjv_defaultCamera(&r.left_camera);
  r.left_camera.type = mjCAMERA_FIXED;
  r.left_camera.fixedcamid = world.left_camera_id();
  r.right_camera = r.left_camera;
  r.right_camera.fixedcamid = world.right_camera_id();

  // Which scene light slot each active model light lands in (mjv_updateScene keeps model order).
  int slot = 0;
  r.scene_light_index.assign(m->nlight, -1);
  for (int i = 0; i < m->nlight; ++i) {
    if (m->light_active[i]) r.scene_light_index[i] = slot++;
  }
  VTRB_CHECK(r.scene_light_index[world.sun_light_id()] >= 0);
  VTRB_CHECK(r.scene_light_index[world.sky_light_id()] >= 0);

  const std::size_t pixels = static_cast<std::size_t>(rig.width()) * rig.height();
  r.rgb.resize(pixels * 3);
  r.depth.resize(pixels);
}

StereoRenderer::~StereoRenderer() {
  // MuJoCo's GL objects must be freed with the context current.
  egl_.MakeCurrent();
  impl_.reset();
}

robot::StereoFrame StereoRenderer::Render(const World& world, const Lighting& lighting) {
  egl_.MakeCurrent();
  const mjModel* m = world.model();
  mjData* d = world.data();
  Impl& r = *impl_;
  const robot::StereoRig& rig = world.rig();
  const mjrRect viewport = {0, 0, rig.width(), rig.height()};

  // Build the scene from the left eye.
  mjv_updateScene(m, d, &r.option, nullptr, &r.left_camera, mjCAT_ALL, &r.scene);
  if (config_.cull_beyond_m > 0.0) {
    CullOutsideView(world.T_world_vehicle() * rig.T_vehicle_left(), rig, config_.cull_beyond_m,
                    r.scene);
  }
  r.scene.flags[mjRND_SHADOW] = lighting.sun_casts_shadows ? 1 : 0;
  r.scene.flags[mjRND_SKYBOX] = 0;  // the sky is painted from the lighting after read-back
  r.scene.flags[mjRND_REFLECTION] = 0;

  r.SetLights(world, lighting);

  robot::StereoFrame frame;
  frame.t_ns = world.t_ns();
  frame.left = robot::RgbImage(rig.width(), rig.height());
  frame.right = robot::RgbImage(rig.width(), rig.height());

  // Left eye: colour, and depth when asked for.
  mjr_render(viewport, &r.scene, &r.context);
  mjr_readPixels(r.rgb.data(), r.depth.data(), viewport, &r.context);
  FlipRowsInto(r.rgb, frame.left);
  const Eigen::Matrix3d R_world_left = (world.T_world_vehicle() * rig.T_vehicle_left()).linear();
  PaintSky(r.depth, rig, R_world_left, lighting, frame.left);
  const double n = m->vis.map.znear * m->stat.extent;
  const double f = m->vis.map.zfar * m->stat.extent;
  const robot::HeadlightConfig& headlight = world.config().grizzly.headlight;
  const bool glow = lighting.headlights_on && lighting.fog_density_per_m > 0.0 &&
                    config_.headlight_fog_glow > 0.0;
  const double tilt = headlight.tilt_down_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d beam_camera = rig.T_vehicle_left().linear().transpose() *
                                      Eigen::Vector3d(std::cos(tilt), 0.0, -std::sin(tilt));
  if (glow) {
    AddHeadlightFogGlow(r.depth, rig, headlight, beam_camera, lighting.fog_density_per_m,
                        config_.headlight_fog_glow, n, f, frame.left);
  }
  if (config_.depth) frame.left_depth = MetresAlongAxis(r.depth, rig, n, f);

  // Right eye: same scene and lights, only the camera moves.
  mjv_updateCamera(m, d, &r.right_camera, &r.scene);
  mjr_render(viewport, &r.scene, &r.context);
  mjr_readPixels(r.rgb.data(), r.depth.data(), viewport, &r.context);
  FlipRowsInto(r.rgb, frame.right);
  PaintSky(r.depth, rig, R_world_left, lighting, frame.right);
  if (glow) {
    AddHeadlightFogGlow(r.depth, rig, headlight, beam_camera, lighting.fog_density_per_m,
                        config_.headlight_fog_glow, n, f, frame.right);
  }
  return frame;
}

}  // namespace vtrb::sim
