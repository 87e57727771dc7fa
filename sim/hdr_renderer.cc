#include "sim/hdr_renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "robot/util/check.h"
#include "scenes/textures.h"
#include "sim/hdr_scene.h"
#include "sim/hdr_shaders.h"
#include "sim/relief_horizon.h"

namespace vtrb::sim {
namespace {

using Matrix4f = Eigen::Matrix4f;

/// Texture units of the surface pass: a material's albedo, relief and two horizon maps; the near
/// and far shadow maps. The sky pass reads its table on unit 3.
constexpr std::array<GLint, 4> kMaterialUnits{0, 1, 5, 6};
constexpr GLint kShadowUnit = 2;
constexpr GLint kFarShadowUnit = 4;
constexpr GLint kSkyUnit = 3;

/// Compiles `sources` (concatenated) as one shader stage; throws with the driver's log on error.
GLuint CompileShader(GLenum stage, std::initializer_list<const char*> sources) {
  const GLuint shader = glCreateShader(stage);
  std::vector<const char*> parts(sources);
  glShaderSource(shader, static_cast<GLsizei>(parts.size()), parts.data(), nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[4096] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("HDR renderer: shader does not compile: ") + log);
  }
  return shader;
}

/// Links a vertex and a fragment stage into a program.
GLuint LinkProgram(GLuint vertex, GLuint fragment) {
  const GLuint program = glCreateProgram();
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  glLinkProgram(program);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[4096] = {};
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    glDeleteProgram(program);
    throw std::runtime_error(std::string("HDR renderer: shaders do not link: ") + log);
  }
  return program;
}

}  // namespace

/// A linked program with its uniform locations looked up once.
class HdrRenderer::Program {
 public:
  Program() = default;
  explicit Program(GLuint id) : id_(id) {}
  GLuint id() const { return id_; }
  GLint operator[](const std::string& name) {
    auto it = locations_.find(name);
    if (it == locations_.end())
      it = locations_.emplace(name, glGetUniformLocation(id_, name.c_str())).first;
    return it->second;
  }

 private:
  GLuint id_ = 0;
  std::map<std::string, GLint> locations_;
};

namespace {

/// The GL projection of a pinhole camera in the vision frame (x right, y down, z forward) whose
/// pixel (0, 0) has its centre at (0, 0), with rows from the top; depth from `near` to `far`.
Matrix4f PinholeProjection(const robot::StereoRig& rig, float near, float far) {
  const float w = static_cast<float>(rig.width());
  const float h = static_cast<float>(rig.height());
  Matrix4f p = Matrix4f::Zero();
  p(0, 0) = static_cast<float>(2.0 * rig.fu() / w);
  p(0, 2) = static_cast<float>(2.0 * (rig.cu() + 0.5) / w - 1.0);
  p(1, 1) = static_cast<float>(-2.0 * rig.fv() / h);
  p(1, 2) = static_cast<float>(1.0 - 2.0 * (rig.cv() + 0.5) / h);
  p(2, 2) = (far + near) / (far - near);
  p(2, 3) = -2.0f * far * near / (far - near);
  p(3, 2) = 1.0f;
  return p;
}

/// World-to-camera transform of a pose (rotation columns: the camera's axes in the world).
Matrix4f ViewMatrix(const Eigen::Matrix3d& R_world_camera, const Eigen::Vector3d& eye) {
  Matrix4f view = Matrix4f::Identity();
  view.topLeftCorner<3, 3>() = R_world_camera.transpose().cast<float>();
  view.topRightCorner<3, 1>() = -(R_world_camera.transpose() * eye).cast<float>();
  return view;
}

/// The sun's direction as its shadow maps take it: azimuth and elevation rounded to `step`
/// radians, so that the static geometry's shadow maps serve while the sun moves within a step.
constexpr double kShadowSunStepRad = 2e-4;  // 0.011 deg: 3 s of the sun's motion

Eigen::Vector3d QuantizedDirection(const Eigen::Vector3d& direction, double step) {
  const Eigen::Vector3d u = direction.normalized();
  const double elevation = std::round(std::asin(std::clamp(u.z(), -1.0, 1.0)) / step) * step;
  const double azimuth = std::round(std::atan2(u.y(), u.x()) / step) * step;
  return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
          std::sin(elevation)};
}

/// Whether the box lies wholly outside one of the clip planes of `view_projection`.
bool OutsideClip(const Matrix4f& view_projection, const Eigen::AlignedBox3f& box) {
  int outside[6] = {};
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3f corner = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(c));
    const Eigen::Vector4f q = view_projection * corner.homogeneous();
    outside[0] += q.x() < -q.w();
    outside[1] += q.x() > q.w();
    outside[2] += q.y() < -q.w();
    outside[3] += q.y() > q.w();
    outside[4] += q.z() < -q.w();
    outside[5] += q.z() > q.w();
  }
  return std::any_of(std::begin(outside), std::end(outside), [](int n) { return n == 8; });
}

/// A geom's pose in the world from mjData, as a 4x4 transform.
Matrix4f GeomPose(const mjData* d, int g) {
  Matrix4f pose = Matrix4f::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose(r, c) = static_cast<float>(d->geom_xmat[9 * g + 3 * r + c]);
    pose(r, 3) = static_cast<float>(d->geom_xpos[3 * g + r]);
  }
  return pose;
}

/// A camera's rotation (vision frame: x right, y down, z forward) and position in the world, from
/// MuJoCo's camera frame (x right, y up, looking along -z).
std::pair<Eigen::Matrix3d, Eigen::Vector3d> CameraPose(const mjData* d, int camera) {
  Eigen::Matrix3d R_mujoco;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R_mujoco(r, c) = d->cam_xmat[9 * camera + 3 * r + c];
  const Eigen::Matrix3d R_world_vision = R_mujoco * Eigen::Vector3d(1, -1, -1).asDiagonal();
  return {R_world_vision, Eigen::Vector3d(d->cam_xpos[3 * camera], d->cam_xpos[3 * camera + 1],
                                          d->cam_xpos[3 * camera + 2])};
}

/// Spotlights the shaders take (kMaxSpots in sim/hdr_shaders.h).
constexpr int kMaxSpots = 12;

}  // namespace

/// One spotlight for the shader.
struct HdrRenderer::Spot {
  Eigen::Vector3f position;
  Eigen::Vector3f axis;
  Eigen::Vector3f candela;
  float cos_cutoff = 0.f;
  float exponent = 0.f;
};

/// The texture objects of a material (shared by the materials of one MuJoCo texture).
struct MaterialTextures {
  GLuint albedo = 0;                ///< 0: untextured
  GLuint relief = 0;                ///< normal and roughness map; 0: none (and no horizon maps)
  std::array<GLuint, 2> horizon{};  ///< the relief's horizon maps, directions 0-3 and 4-7
  float roughness = 0.8f;           ///< where the relief gives none per texel
  float texture_size = 1.f;         ///< texels across the maps
};

struct HdrRenderer::Impl {
  HdrScene scene;
  std::vector<MaterialTextures> material_textures;  ///< per material
  std::vector<GLuint> textures;                     ///< all texture objects, to free
  GLuint vao = 0, vertex_buffer = 0, index_buffer = 0, empty_vao = 0;
  GLuint frame_buffer = 0, colour = 0, depth = 0;
  /// The sun's two shadow cascades: near (fine) and far. Each frame's map is its cascade's static
  /// map with the moving geometry drawn over it; the static map is redrawn only when its view
  /// (static_view) changes.
  std::array<GLuint, 2> shadow_buffer{}, shadow_map{};
  std::array<GLuint, 2> static_shadow_buffer{}, static_shadow_map{};
  std::array<std::optional<Matrix4f>, 2> static_view;
  GLuint sky_texture = 0;
  Program surface, shadow, sky;
  Matrix4f projection;
  float near_m = 0.05f, far_m = 2000.f;
  std::vector<float> readback;
  /// The sky of the last frame, kept while the sun stays where it was.
  std::optional<Sky> last_sky;
  Eigen::Vector3d last_to_sun{0, 0, 0};
  std::array<Eigen::Vector3f, 9> sky_sh{};
  std::array<float, 3> sun_lux{};  ///< of the last frame
  std::array<Matrix4f, 2> shadow_matrix{Matrix4f::Identity(), Matrix4f::Identity()};

  ~Impl() {
    for (GLuint t : textures) glDeleteTextures(1, &t);
    glDeleteTextures(1, &colour);
    glDeleteTextures(2, shadow_map.data());
    glDeleteTextures(2, static_shadow_map.data());
    glDeleteTextures(1, &sky_texture);
    glDeleteRenderbuffers(1, &depth);
    glDeleteFramebuffers(1, &frame_buffer);
    glDeleteFramebuffers(2, shadow_buffer.data());
    glDeleteFramebuffers(2, static_shadow_buffer.data());
    glDeleteBuffers(1, &vertex_buffer);
    glDeleteBuffers(1, &index_buffer);
    glDeleteVertexArrays(1, &vao);
    glDeleteVertexArrays(1, &empty_vao);
    glDeleteProgram(surface.id());
    glDeleteProgram(shadow.id());
    glDeleteProgram(sky.id());
  }

  /// Every visible geom of the model at the poses of `d`, into one vertex and index buffer.
  void UploadGeometry(const mjModel* m, const mjData* d);
  /// Albedo and relief textures of the scene's materials (relief from MakeSurface, `texture_seed`).
  void UploadMaterials(const mjModel* m, std::uint64_t texture_seed);
  /// The eyes' frame buffer, the two shadow maps with their static copies, and the sky table.
  void MakeTargets(const robot::StereoRig& rig, int shadow_px, int far_shadow_px);

  enum class Geometry { kAll, kStatic, kMoving };

  /// Draws the batches of `which` geometry that `view_projection` can see, with `program`'s model
  /// uniforms.
  void DrawBatches(const mjData* d, Program& program, const Matrix4f& view_projection, bool shade,
                   Geometry which = Geometry::kAll) {
    glUniformMatrix4fv(program["u_view_projection"], 1, GL_FALSE, view_projection.data());
    const GLint model_location = program["u_model"];
    const GLint rotation_location = shade ? program["u_model_rotation"] : -1;
    int bound_material = -1;
    for (const HdrBatch& batch : scene.batches) {
      if (which != Geometry::kAll && (batch.geom >= 0) != (which == Geometry::kMoving)) continue;
      const Matrix4f model = batch.geom >= 0 ? GeomPose(d, batch.geom) : Matrix4f::Identity();
      if (OutsideClip(view_projection * model, batch.bounds)) continue;
      glUniformMatrix4fv(model_location, 1, GL_FALSE, model.data());
      if (shade) {
        const Eigen::Matrix3f rotation = model.topLeftCorner<3, 3>();
        glUniformMatrix3fv(rotation_location, 1, GL_FALSE, rotation.data());
        if (batch.material != bound_material) BindMaterial(batch.material);
        bound_material = batch.material;
      }
      glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(batch.count), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(static_cast<std::uintptr_t>(batch.first) *
                                                   sizeof(std::uint32_t)));
    }
  }

  void BindMaterial(int m) {
    const HdrMaterial& material = scene.materials[m];
    glUniform3f(surface["u_tint"], material.tint[0], material.tint[1], material.tint[2]);
    glUniform1f(surface["u_specular"], static_cast<float>(material.specular));
    const MaterialTextures& maps = material_textures[m];
    glUniform1f(surface["u_roughness"], maps.roughness);
    glUniform1i(surface["u_has_texture"], maps.albedo != 0);
    glUniform1i(surface["u_has_relief"], maps.relief != 0);
    glUniform1f(surface["u_texture_size"], maps.texture_size);
    const std::array<GLuint, 4> units{maps.albedo, maps.relief, maps.horizon[0], maps.horizon[1]};
    for (std::size_t i = 0; i < units.size(); ++i) {
      glActiveTexture(GL_TEXTURE0 + kMaterialUnits[i]);
      glBindTexture(GL_TEXTURE_2D, units[i]);
    }
  }
};

void HdrRenderer::Impl::UploadGeometry(const mjModel* m, const mjData* d) {
  Impl& r = *this;
  // Geometry: every visible geom, static ones in the world frame, into one vertex buffer.
  r.scene = BuildHdrScene(m, d, {});
  glGenVertexArrays(1, &r.vao);
  glGenVertexArrays(1, &r.empty_vao);
  glBindVertexArray(r.vao);
  glGenBuffers(1, &r.vertex_buffer);
  glBindBuffer(GL_ARRAY_BUFFER, r.vertex_buffer);
  glBufferData(GL_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(r.scene.vertices.size() * sizeof(HdrVertex)),
               r.scene.vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &r.index_buffer);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, r.index_buffer);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(r.scene.indices.size() * sizeof(std::uint32_t)),
               r.scene.indices.data(), GL_STATIC_DRAW);
  const auto attribute = [](GLuint index, GLint size, std::size_t offset) {
    glEnableVertexAttribArray(index);
    glVertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, sizeof(HdrVertex),
                          reinterpret_cast<const void*>(offset));
  };
  attribute(0, 3, offsetof(HdrVertex, position));
  attribute(1, 3, offsetof(HdrVertex, normal));
  attribute(2, 4, offsetof(HdrVertex, tangent));
  attribute(3, 2, offsetof(HdrVertex, uv));
}

void HdrRenderer::Impl::UploadMaterials(const mjModel* m, std::uint64_t texture_seed) {
  Impl& r = *this;
  // Materials: albedo and relief of each texture, made once per texture.
  std::map<int, MaterialTextures> by_texture;  // MuJoCo texture -> its objects
  const auto new_texture = [&] {
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    r.textures.push_back(id);
    return id;
  };
  const auto make_texture = [&](GLint internal, int size, GLenum format, GLenum type,
                                const void* data) {
    const GLuint id = new_texture();
    glTexImage2D(GL_TEXTURE_2D, 0, internal, size, size, 0, format, type, data);
    glGenerateMipmap(GL_TEXTURE_2D);
    return id;
  };
  for (const HdrMaterial& material : r.scene.materials) {
    MaterialTextures maps;
    if (material.texture >= 0) {
      auto it = by_texture.find(material.texture);
      if (it == by_texture.end()) {
        const int size = m->tex_width[material.texture];
        maps.texture_size = static_cast<float>(size);
        const std::string name = material.texture_name;
        const auto kind =
            name.rfind("tex_", 0) == 0 ? scenes::TextureFromName(name.substr(4)) : std::nullopt;
        if (kind && m->tex_height[material.texture] == size) {
          // A procedural texture of the world: its albedo and relief from the same seed.
          const scenes::SurfaceMaps surface = scenes::MakeSurface(*kind, size, texture_seed);
          const std::vector<float> normals = scenes::TangentNormals(surface.height, size);
          std::vector<float> packed(static_cast<std::size_t>(size) * size * 3);
          // Packed as (normal x, normal y, roughness): the shader rebuilds normal z.
          for (std::size_t p = 0; p < surface.height.size(); ++p) {
            packed[3 * p + 0] = normals[3 * p + 0];
            packed[3 * p + 1] = normals[3 * p + 1];
            packed[3 * p + 2] =
                surface.roughness_map.empty() ? surface.roughness : surface.roughness_map[p];
          }
          maps.albedo =
              make_texture(GL_SRGB8, size, GL_RGB, GL_UNSIGNED_BYTE, surface.albedo.pixels.data());
          maps.relief = make_texture(GL_RGB16F, size, GL_RGB, GL_FLOAT, packed.data());
          maps.roughness = static_cast<float>(surface.roughness);
          // The horizon maps, one mip level each from the height's own mip chain.
          const std::vector<HorizonLevel> levels = ReliefHorizons(surface.height, size);
          for (int half = 0; half < 2; ++half) {
            maps.horizon[half] = new_texture();
            // One mip level a tap: a horizon of two levels' mixed heights is no level's.
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
            for (std::size_t level = 0; level < levels.size(); ++level) {
              glTexImage2D(GL_TEXTURE_2D, static_cast<GLint>(level), GL_RGBA8,
                           levels[level].size_px, levels[level].size_px, 0, GL_RGBA,
                           GL_UNSIGNED_BYTE, levels[level].rgba[half].data());
            }
          }
        } else {
          // Another texture: MuJoCo's pixels, no relief.
          maps.albedo = make_texture(GL_SRGB8, size, GL_RGB, GL_UNSIGNED_BYTE,
                                     m->tex_rgb + m->tex_adr[material.texture]);
        }
        it = by_texture.emplace(material.texture, maps).first;
      }
      maps = it->second;
    }
    r.material_textures.push_back(maps);
  }
}

void HdrRenderer::Impl::MakeTargets(const robot::StereoRig& rig, int shadow_px, int far_shadow_px) {
  Impl& r = *this;
  // The eyes' frame buffer: radiance and depth along the axis in RGBA32F, and a depth buffer.
  glGenTextures(1, &r.colour);
  glBindTexture(GL_TEXTURE_2D, r.colour);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, rig.width(), rig.height(), 0, GL_RGBA, GL_FLOAT,
               nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glGenRenderbuffers(1, &r.depth);
  glBindRenderbuffer(GL_RENDERBUFFER, r.depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, rig.width(), rig.height());
  glGenFramebuffers(1, &r.frame_buffer);
  glBindFramebuffer(GL_FRAMEBUFFER, r.frame_buffer);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, r.colour, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, r.depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("HDR renderer: the RGBA32F frame buffer is not complete");
  }

  // The sun's shadow maps: depth with comparison, filtered (bilinear percentage-closer), and the
  // static geometry's depth that each frame's map starts from.
  glGenTextures(2, r.shadow_map.data());
  glGenFramebuffers(2, r.shadow_buffer.data());
  glGenTextures(2, r.static_shadow_map.data());
  glGenFramebuffers(2, r.static_shadow_buffer.data());
  for (int c = 0; c < 2; ++c) {
    const int px = c == 0 ? shadow_px : far_shadow_px;
    glBindTexture(GL_TEXTURE_2D, r.static_shadow_map[c]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, px, px, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                 nullptr);
    glBindFramebuffer(GL_FRAMEBUFFER, r.static_shadow_buffer[c]);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D,
                           r.static_shadow_map[c], 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("HDR renderer: the static shadow frame buffer is not complete");
    }
    glBindTexture(GL_TEXTURE_2D, r.shadow_map[c]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, px, px, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                 nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glBindFramebuffer(GL_FRAMEBUFFER, r.shadow_buffer[c]);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, r.shadow_map[c], 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("HDR renderer: the shadow frame buffer is not complete");
    }
  }

  // The sky's lat-long table.
  glGenTextures(1, &r.sky_texture);
  glBindTexture(GL_TEXTURE_2D, r.sky_texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

HdrRenderer::HdrRenderer(const World& world, const Config& config)
    : config_(config), impl_(std::make_unique<Impl>()) {
  egl_.MakeCurrent();
  Impl& r = *impl_;
  const mjModel* m = world.model();
  const robot::StereoRig& rig = world.rig();

  // Shaders.
  r.surface = Program(LinkProgram(
      CompileShader(GL_VERTEX_SHADER, {shaders::kSurfaceVertex}),
      CompileShader(GL_FRAGMENT_SHADER, {shaders::kCommon, shaders::kSurfaceFragment})));
  r.shadow = Program(LinkProgram(CompileShader(GL_VERTEX_SHADER, {shaders::kShadowVertex}),
                                 CompileShader(GL_FRAGMENT_SHADER, {shaders::kShadowFragment})));
  r.sky = Program(
      LinkProgram(CompileShader(GL_VERTEX_SHADER, {shaders::kSkyVertex}),
                  CompileShader(GL_FRAGMENT_SHADER, {shaders::kCommon, shaders::kSkyFragment})));

  // Geometry, materials, render targets.
  r.UploadGeometry(m, world.data());
  r.UploadMaterials(m, world.texture_seed());
  r.MakeTargets(rig, config.shadow_map_px, config.far_shadow_map_px);

  r.projection = PinholeProjection(rig, r.near_m, r.far_m);
  r.readback.resize(static_cast<std::size_t>(rig.width()) * rig.height() * 4);
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    throw std::runtime_error("HDR renderer: OpenGL error " + std::to_string(error) + " at set-up");
  }
}

double HdrRenderer::ShadowHalfWidth(int cascade) const {
  return cascade == 0 ? config_.shadow_half_width_m : config_.far_shadow_half_width_m;
}

int HdrRenderer::ShadowMapPx(int cascade) const {
  return cascade == 0 ? config_.shadow_map_px : config_.far_shadow_map_px;
}

const std::array<float, 3>& HdrRenderer::last_sun_illuminance_lux() const { return impl_->sun_lux; }

HdrRenderer::~HdrRenderer() {
  egl_.MakeCurrent();
  impl_.reset();
}

/// The light of one frame, as the shaders take it.
struct HdrRenderer::FrameLight {
  Eigen::Vector3d to_sun;
  Eigen::Vector3f sun_lux = Eigen::Vector3f::Zero();  ///< direct normal, after the fog layer
  bool sun_on = false;
  std::array<Eigen::Vector3f, 9> sky_sh{};  ///< irradiance of sky and ground, L2 SH, lux
  Eigen::Vector3f fog_ambient = Eigen::Vector3f::Zero();  ///< radiance the fog scatters
  double fog_density = 0.0;
  double fog_layer_m = 0.0;
  std::vector<Spot> spots;  ///< the headlights first
  int headlight_count = 0;
};

HdrRenderer::FrameLight HdrRenderer::LightOf(const World& world, const Lighting& lighting,
                                             const Eigen::Vector3d& eye) {
  Impl& r = *impl_;
  FrameLight light;
  light.to_sun = lighting.to_sun_world.normalized();
  light.fog_density = lighting.fog_density_per_m;
  light.fog_layer_m = lighting.fog_layer_height_m;

  // The sky for the sun's direction (rebuilt when the sun has moved).
  if (!r.last_sky || (light.to_sun - r.last_to_sun).norm() > 1e-9) {
    r.last_sky.emplace(light.to_sun, config_.sky);
    r.last_to_sun = light.to_sun;
    r.sky_sh = r.last_sky->IrradianceSh();
    constexpr int kSkyWidth = 128;
    constexpr int kSkyHeight = 64;
    const std::vector<float> table = r.last_sky->BakeLatLong(kSkyWidth, kSkyHeight);
    glBindTexture(GL_TEXTURE_2D, r.sky_texture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, kSkyWidth, kSkyHeight, 0, GL_RGB, GL_FLOAT,
                 table.data());
  }
  const Sky& sky = *r.last_sky;

  // The sun through the fog layer: what the beam loses on the way down.
  const double sin_elevation = light.to_sun.z();
  Eigen::Vector3f sun_lux = sky.SunIlluminance();
  light.sky_sh = r.sky_sh;
  if (light.fog_density > 0.0 && sin_elevation > 0.0) {
    const double beam = std::exp(-light.fog_density * light.fog_layer_m / sin_elevation);
    // Forward-scattered light lost from the beam reaches the ground as diffuse light from the
    // upper hemisphere, uniform: E(n) = E_up (1 + n_z) / 2, in the SH's constant and z terms.
    const Eigen::Vector3f diffuse = (0.6 * (1.0 - beam) * sin_elevation) * sun_lux;
    light.sky_sh[0] += (0.5f / 0.282095f) * diffuse;
    light.sky_sh[2] += (0.5f / 0.488603f) * diffuse;
    sun_lux *= static_cast<float>(beam);
  }
  light.sun_on = sin_elevation > 0.0 && sun_lux.maxCoeff() > 0.0f;
  if (light.sun_on) light.sun_lux = sun_lux;
  for (int k = 0; k < 3; ++k) r.sun_lux[k] = light.sun_lux[k];

  // The diffuse light fog scatters: half sky from above, half the ground's reflection.
  const Eigen::Vector3f sky_lux = sky.HorizontalSkyIlluminance();
  const float ground_albedo = static_cast<float>(config_.sky.ground_albedo);
  const float sun_down = static_cast<float>(std::max(sin_elevation, 0.0));
  light.fog_ambient = (0.5f / static_cast<float>(std::numbers::pi)) *
                      (sky_lux + ground_albedo * (sky_lux + sun_down * light.sun_lux));

  // Spotlights: the headlights from mjData, then the nearest lit street lamps.
  const mjData* d = world.data();
  if (lighting.headlights_on) {
    const robot::HeadlightConfig& headlight = world.config().grizzly.headlight;
    for (int id : world.headlight_ids()) {
      Spot spot;
      spot.position = Eigen::Vector3d(d->light_xpos[3 * id], d->light_xpos[3 * id + 1],
                                      d->light_xpos[3 * id + 2])
                          .cast<float>();
      spot.axis = Eigen::Vector3d(d->light_xdir[3 * id], d->light_xdir[3 * id + 1],
                                  d->light_xdir[3 * id + 2])
                      .normalized()
                      .cast<float>();
      // White LED: the same intensity in each channel.
      spot.candela = Eigen::Vector3f::Constant(static_cast<float>(config_.headlight_intensity_cd));
      spot.cos_cutoff = static_cast<float>(std::cos(headlight.cutoff_deg * std::numbers::pi / 180));
      spot.exponent = static_cast<float>(headlight.exponent);
      light.spots.push_back(spot);
      ++light.headlight_count;
    }
  }
  if (lighting.street_lamps_on) {
    std::vector<std::pair<double, Eigen::Vector3d>> lamps;
    for (const Eigen::Vector3d& lamp : world.street_lamps()) {
      lamps.emplace_back((lamp - eye).norm(), lamp);
    }
    std::sort(lamps.begin(), lamps.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [distance, lamp] : lamps) {
      if (static_cast<int>(light.spots.size()) >= kMaxSpots || distance > 80.0) break;
      // A warm white (about 3000 K) LED street lamp, shining down.
      light.spots.push_back({.position = lamp.cast<float>(),
                             .axis = -Eigen::Vector3f::UnitZ(),
                             .candela = static_cast<float>(config_.street_lamp_intensity_cd) *
                                        Eigen::Vector3f(1.0f, 0.82f, 0.62f),
                             .cos_cutoff = static_cast<float>(
                                 std::cos(config_.street_lamp_cutoff_deg * std::numbers::pi / 180)),
                             .exponent = 1.0f});
    }
  }
  return light;
}

void HdrRenderer::SetLightUniforms(Program& p, const FrameLight& light,
                                   const Eigen::Vector3d& eye) {
  glUniform3fv(p["u_sky_sh"], 9, light.sky_sh[0].data());
  glUniform1i(p["u_spot_count"], static_cast<int>(light.spots.size()));
  glUniform1i(p["u_headlight_count"], light.headlight_count);
  for (std::size_t i = 0; i < light.spots.size(); ++i) {
    const Spot& spot = light.spots[i];
    const std::string index = "[" + std::to_string(i) + "]";
    glUniform3fv(p["u_spot_position" + index], 1, spot.position.data());
    glUniform3fv(p["u_spot_axis" + index], 1, spot.axis.data());
    glUniform3fv(p["u_spot_cd" + index], 1, spot.candela.data());
    glUniform1f(p["u_spot_cos_cutoff" + index], spot.cos_cutoff);
    glUniform1f(p["u_spot_exponent" + index], spot.exponent);
  }
  const Eigen::Vector3f to_sun = light.to_sun.cast<float>();
  glUniform3fv(p["u_to_sun"], 1, to_sun.data());
  glUniform3fv(p["u_sun_lux"], 1, light.sun_lux.data());
  glUniform1f(p["u_fog_density"], static_cast<float>(light.fog_density));
  glUniform1f(p["u_fog_g"], static_cast<float>(config_.fog_asymmetry));
  glUniform3fv(p["u_fog_ambient"], 1, light.fog_ambient.data());
  const Eigen::Vector3f eye_f = eye.cast<float>();
  glUniform3fv(p["u_eye"], 1, eye_f.data());
}

void HdrRenderer::RenderShadowMaps(const mjData* d, const FrameLight& light,
                                   const Eigen::Matrix3d& R_world_camera,
                                   const Eigen::Vector3d& eye) {
  Impl& r = *impl_;
  // Orthographic views along the sun over squares ahead of the camera, a near one (fine texels)
  // inside a far one.
  Eigen::Vector3d ahead = R_world_camera.col(2);
  ahead.z() = 0.0;
  ahead = ahead.norm() > 1e-6 ? ahead.normalized() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d forward = -QuantizedDirection(light.to_sun, kShadowSunStepRad);
  const Eigen::Vector3d up_hint =
      std::abs(forward.z()) > 0.99 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d right = forward.cross(up_hint).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  const std::array<double, 2> ahead_m{config_.shadow_ahead_m,
                                      config_.far_shadow_half_width_m - 10.0};
  for (int c = 0; c < 2; ++c) {
    const float half = static_cast<float>(ShadowHalfWidth(c));
    const int px = ShadowMapPx(c);
    // The centre on a grid of whole texels across the sun and along it, a tenth of the map
    // apart, so that the static geometry's map serves while the camera moves within a cell, and
    // still scenes give still shadows.
    const double cell = std::round(0.1 * px) * 2.0 * ShadowHalfWidth(c) / px;
    const Eigen::Vector3d wanted = eye + ahead_m[c] * ahead;
    const Eigen::Vector3d centre = std::round(wanted.dot(right) / cell) * cell * right +
                                   std::round(wanted.dot(up) / cell) * cell * up +
                                   std::round(wanted.dot(forward) / cell) * cell * forward;
    constexpr float kDepthRange = 400.f;  // metres either side of the centre along the sun
    Matrix4f view = Matrix4f::Identity();
    view.block<1, 3>(0, 0) = right.transpose().cast<float>();
    view.block<1, 3>(1, 0) = up.transpose().cast<float>();
    view.block<1, 3>(2, 0) = forward.transpose().cast<float>();
    view.topRightCorner<3, 1>() = -(view.topLeftCorner<3, 3>() * centre.cast<float>());
    Matrix4f ortho = Matrix4f::Identity();
    ortho(0, 0) = 1.f / half;
    ortho(1, 1) = 1.f / half;
    ortho(2, 2) = 1.f / kDepthRange;
    const Matrix4f light_view_projection = ortho * view;
    Matrix4f to_texture = Matrix4f::Identity();
    to_texture.topLeftCorner<3, 3>() *= 0.5f;
    to_texture.topRightCorner<3, 1>().setConstant(0.5f);
    r.shadow_matrix[c] = to_texture * light_view_projection;

    // Depth only, pushed back by the slope so lit surfaces do not shadow themselves: the static
    // geometry when the view has changed, then the moving geometry over a copy of it.
    glViewport(0, 0, px, px);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.5f, 2.0f);
    glUseProgram(r.shadow.id());
    if (r.static_view[c] != light_view_projection) {
      glBindFramebuffer(GL_FRAMEBUFFER, r.static_shadow_buffer[c]);
      glClear(GL_DEPTH_BUFFER_BIT);
      r.DrawBatches(d, r.shadow, light_view_projection, false, Impl::Geometry::kStatic);
      r.static_view[c] = light_view_projection;
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r.static_shadow_buffer[c]);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, r.shadow_buffer[c]);
    glBlitFramebuffer(0, 0, px, px, 0, 0, px, px, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, r.shadow_buffer[c]);
    r.DrawBatches(d, r.shadow, light_view_projection, false, Impl::Geometry::kMoving);
    glDisable(GL_POLYGON_OFFSET_FILL);
  }
}

void HdrRenderer::RenderEye(const World& world, const FrameLight& light,
                            const Eigen::Matrix3d& R_world_camera, const Eigen::Vector3d& eye,
                            RadianceImage& image, robot::DepthImage* depth) {
  Impl& r = *impl_;
  const mjData* d = world.data();
  const robot::StereoRig& rig = world.rig();
  glBindFramebuffer(GL_FRAMEBUFFER, r.frame_buffer);
  glViewport(0, 0, rig.width(), rig.height());
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const Matrix4f view_projection = r.projection * ViewMatrix(R_world_camera, eye);

  // Depth first, then shade only the nearest surface of each pixel.
  glBindVertexArray(r.vao);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glUseProgram(r.shadow.id());
  r.DrawBatches(d, r.shadow, view_projection, false);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_FALSE);

  // Surfaces.
  glUseProgram(r.surface.id());
  SetLightUniforms(r.surface, light, eye);
  const Eigen::Vector3f forward = R_world_camera.col(2).cast<float>();
  glUniform3fv(r.surface["u_forward"], 1, forward.data());
  glUniform1i(r.surface["u_sun_on"], light.sun_on);
  glUniformMatrix4fv(r.surface["u_shadow_matrix"], 1, GL_FALSE, r.shadow_matrix[0].data());
  glUniformMatrix4fv(r.surface["u_far_shadow_matrix"], 1, GL_FALSE, r.shadow_matrix[1].data());
  glUniform1f(r.surface["u_shadow_texel_m"],
              static_cast<float>(2.0 * ShadowHalfWidth(0) / ShadowMapPx(0)));
  glUniform1f(r.surface["u_far_shadow_texel_m"],
              static_cast<float>(2.0 * ShadowHalfWidth(1) / ShadowMapPx(1)));
  glUniform1i(r.surface["u_albedo"], kMaterialUnits[0]);
  glUniform1i(r.surface["u_relief"], kMaterialUnits[1]);
  glUniform1i(r.surface["u_horizon_a"], kMaterialUnits[2]);
  glUniform1i(r.surface["u_horizon_b"], kMaterialUnits[3]);
  glUniform1i(r.surface["u_shadow_map"], kShadowUnit);
  glUniform1i(r.surface["u_far_shadow_map"], kFarShadowUnit);
  glActiveTexture(GL_TEXTURE0 + kShadowUnit);
  glBindTexture(GL_TEXTURE_2D, r.shadow_map[0]);
  glActiveTexture(GL_TEXTURE0 + kFarShadowUnit);
  glBindTexture(GL_TEXTURE_2D, r.shadow_map[1]);
  r.DrawBatches(d, r.surface, view_projection, true);

  // The sky where nothing was drawn.
  glUseProgram(r.sky.id());
  SetLightUniforms(r.sky, light, eye);
  const Eigen::Matrix3f camera_to_world = R_world_camera.cast<float>();
  glUniformMatrix3fv(r.sky["u_camera_to_world"], 1, GL_FALSE, camera_to_world.data());
  glUniform4f(r.sky["u_intrinsics"], static_cast<float>(rig.fu()), static_cast<float>(rig.fv()),
              static_cast<float>(rig.cu()), static_cast<float>(rig.cv()));
  glUniform1f(r.sky["u_image_height"], static_cast<float>(rig.height()));
  glUniform1f(r.sky["u_fog_layer_m"], static_cast<float>(light.fog_layer_m));
  glUniform1i(r.sky["u_sky"], kSkyUnit);
  glActiveTexture(GL_TEXTURE0 + kSkyUnit);
  glBindTexture(GL_TEXTURE_2D, r.sky_texture);
  glBindVertexArray(r.empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthMask(GL_TRUE);

  // Read back: radiance top row first, and the depth the shader wrote (negative: the sky).
  glReadPixels(0, 0, rig.width(), rig.height(), GL_RGBA, GL_FLOAT, r.readback.data());
  image = RadianceImage(rig.width(), rig.height());
  if (depth != nullptr) {
    depth->width = rig.width();
    depth->height = rig.height();
    depth->metres.assign(static_cast<std::size_t>(rig.width()) * rig.height(), 0.f);
  }
  for (int row = 0; row < rig.height(); ++row) {
    const float* src =
        r.readback.data() + static_cast<std::size_t>(rig.height() - 1 - row) * rig.width() * 4;
    float* dst = image.Row(row);
    for (int col = 0; col < rig.width(); ++col) {
      for (int k = 0; k < 3; ++k) dst[3 * col + k] = src[4 * col + k];
      if (depth != nullptr) {
        const float z = src[4 * col + 3];
        depth->metres[static_cast<std::size_t>(row) * rig.width() + col] =
            z > 0.f ? z : std::numeric_limits<float>::infinity();
      }
    }
  }
}

RadianceFrame HdrRenderer::Render(const World& world, const Lighting& lighting) {
  egl_.MakeCurrent();
  const mjData* d = world.data();
  const auto [R_world_left, left_eye] = CameraPose(d, world.left_camera_id());
  const auto [R_world_right, right_eye] = CameraPose(d, world.right_camera_id());
  const FrameLight light = LightOf(world, lighting, left_eye);

  // The sun's shadow maps, then each eye.
  glBindVertexArray(impl_->vao);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  if (light.sun_on) RenderShadowMaps(d, light, R_world_left, left_eye);
  RadianceFrame frame;
  frame.t_ns = world.t_ns();
  robot::DepthImage depth;
  RenderEye(world, light, R_world_left, left_eye, frame.left, config_.depth ? &depth : nullptr);
  if (config_.depth) frame.left_depth = std::move(depth);
  RenderEye(world, light, R_world_right, right_eye, frame.right, nullptr);

  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    throw std::runtime_error("HDR renderer: OpenGL error " + std::to_string(error));
  }
  return frame;
}

}  // namespace vtrb::sim
