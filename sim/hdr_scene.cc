#include "sim/hdr_scene.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

namespace vtrb::sim {
namespace {

using Eigen::Vector2f;
using Eigen::Vector3f;

/// Triangles of one geom in its own frame, before placement.
struct Mesh {
  std::vector<HdrVertex> vertices;
  std::vector<std::uint32_t> indices;

  /// Adds a vertex; `tangent` is the surface direction of increasing u, `v_sign` the side of
  /// increasing v (v = v_sign * normal x tangent).
  std::uint32_t Add(const Vector3f& p, const Vector3f& n, const Vector3f& tangent, float v_sign,
                    const Vector2f& uv) {
    vertices.push_back({{p.x(), p.y(), p.z()},
                        {n.x(), n.y(), n.z()},
                        {tangent.x(), tangent.y(), tangent.z(), v_sign},
                        {uv.x(), uv.y()}});
    return static_cast<std::uint32_t>(vertices.size() - 1);
  }
  void Triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    indices.insert(indices.end(), {a, b, c});
  }
  /// Two triangles a cell over `rows` x `cols` cells of vertices laid out row by row from
  /// `first`, (cols + 1) a row, counter-clockwise seen from outside a latitude-longitude grid.
  void Grid(std::uint32_t first, int rows, int cols) {
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        const std::uint32_t a = first + i * (cols + 1) + j;
        const std::uint32_t b = a + cols + 1;
        Triangle(a, b, a + 1);
        Triangle(a + 1, b, b + 1);
      }
    }
  }
};

/// A unit tangent perpendicular to `n` (for surfaces without a natural u direction).
Vector3f AnyTangent(const Vector3f& n) {
  const Vector3f axis = std::abs(n.z()) < 0.9f ? Vector3f::UnitZ() : Vector3f::UnitX();
  return axis.cross(n).normalized();
}

/// A rectangle with corner `origin`, edges `du` and `dv` (u and v of the texture run along them),
/// facing du x dv; texture coordinates scaled by `per_m` from `uv0`.
void AddQuad(Mesh& mesh, const Vector3f& origin, const Vector3f& du, const Vector3f& dv,
             const Vector2f& uv0, float per_m) {
  const Vector3f n = du.cross(dv).normalized();
  const Vector3f t = du.normalized();
  const float lu = du.norm() * per_m;
  const float lv = dv.norm() * per_m;
  const std::uint32_t a = mesh.Add(origin, n, t, 1.f, uv0);
  const std::uint32_t b = mesh.Add(origin + du, n, t, 1.f, uv0 + Vector2f(lu, 0));
  const std::uint32_t c = mesh.Add(origin + du + dv, n, t, 1.f, uv0 + Vector2f(lu, lv));
  const std::uint32_t d = mesh.Add(origin + dv, n, t, 1.f, uv0 + Vector2f(0, lv));
  mesh.Triangle(a, b, c);
  mesh.Triangle(a, c, d);
}

void AddBox(Mesh& mesh, const Vector3f& h, float per_m) {
  const Vector3f x(2 * h.x(), 0, 0), y(0, 2 * h.y(), 0), z(0, 0, 2 * h.z());
  const Vector3f lo = -h;
  AddQuad(mesh, lo + z, x, y, {0, 0}, per_m);       // top (+z)
  AddQuad(mesh, lo + y, x, -y, {0, 0}, per_m);      // bottom (-z)
  AddQuad(mesh, lo, x, z, {0, 0}, per_m);           // -y
  AddQuad(mesh, lo + x + y, -x, z, {0, 0}, per_m);  // +y
  AddQuad(mesh, lo + y, -y, z, {0, 0}, per_m);      // -x
  AddQuad(mesh, lo + x, y, z, {0, 0}, per_m);       // +x
}

/// An ellipsoid with radii `r` (a sphere when equal): a latitude-longitude grid, u along the
/// equator and v from pole to pole, in metres of the equator's and a meridian's arc.
void AddEllipsoid(Mesh& mesh, const Vector3f& r, int slices, int stacks, float per_m) {
  const float pi = std::numbers::pi_v<float>;
  const float mean_r = (r.x() + r.y() + r.z()) / 3.f;
  const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
  for (int i = 0; i <= stacks; ++i) {
    const float polar = pi * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      const float azimuth = 2 * pi * j / slices;
      const Vector3f unit(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
                          std::cos(polar));
      const Vector3f p = unit.cwiseProduct(r);
      const Vector3f n = unit.cwiseQuotient(r).normalized();
      Vector3f t = Vector3f(-std::sin(azimuth), std::cos(azimuth), 0).cwiseProduct(r);
      t = (t - t.dot(n) * n).normalized();
      mesh.Add(p, n, t, -1.f, Vector2f(azimuth * mean_r, polar * mean_r) * per_m);
    }
  }
  mesh.Grid(first, stacks, slices);
}

/// The side of a cylinder of `radius` from z0 to z1, u around it and v along it.
void AddTube(Mesh& mesh, float radius, float z0, float z1, int slices, float per_m) {
  const float pi = std::numbers::pi_v<float>;
  const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
  for (int j = 0; j <= slices; ++j) {
    const float azimuth = 2 * pi * j / slices;
    const Vector3f n(std::cos(azimuth), std::sin(azimuth), 0);
    const Vector3f t(-std::sin(azimuth), std::cos(azimuth), 0);
    const float u = azimuth * radius * per_m;
    // v runs down the side (v = -normal x tangent = -z), as image rows run down.
    mesh.Add(radius * n + Vector3f(0, 0, z0), n, t, -1.f, {u, -z0 * per_m});
    mesh.Add(radius * n + Vector3f(0, 0, z1), n, t, -1.f, {u, -z1 * per_m});
  }
  for (int j = 0; j < slices; ++j) {
    const std::uint32_t a = first + 2 * j;
    mesh.Triangle(a, a + 2, a + 1);
    mesh.Triangle(a + 1, a + 2, a + 3);
  }
}

/// A disc of `radius` at height z facing +z (up) or -z.
void AddDisc(Mesh& mesh, float radius, float z, bool up, int slices, float per_m) {
  const float pi = std::numbers::pi_v<float>;
  const Vector3f n(0, 0, up ? 1.f : -1.f);
  const Vector3f t(1, 0, 0);
  const float v_sign = 1.f;
  const std::uint32_t centre = mesh.Add({0, 0, z}, n, t, v_sign, {0, 0});
  for (int j = 0; j <= slices; ++j) {
    const float azimuth = 2 * pi * j / slices;
    const Vector3f p(radius * std::cos(azimuth), radius * std::sin(azimuth), z);
    mesh.Add(p, n, t, v_sign, Vector2f(p.x(), up ? p.y() : -p.y()) * per_m);
  }
  for (int j = 0; j < slices; ++j) {
    const std::uint32_t a = centre + 1 + j;
    if (up)
      mesh.Triangle(centre, a, a + 1);
    else
      mesh.Triangle(centre, a + 1, a);
  }
}

/// Half a sphere of `radius` centred at height z, bulging towards +z (up) or -z.
void AddDome(Mesh& mesh, float radius, float z, bool up, int slices, int stacks, float per_m) {
  const float pi = std::numbers::pi_v<float>;
  const int half = std::max(2, stacks / 2);
  const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
  for (int i = 0; i <= half; ++i) {
    const float polar = (up ? 0.f : 0.5f * pi) + 0.5f * pi * i / half;
    for (int j = 0; j <= slices; ++j) {
      const float azimuth = 2 * pi * j / slices;
      const Vector3f n(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
                       std::cos(polar));
      const Vector3f t(-std::sin(azimuth), std::cos(azimuth), 0);
      mesh.Add(radius * n + Vector3f(0, 0, z), n, t, -1.f,
               Vector2f(azimuth * radius, polar * radius) * per_m);
    }
  }
  mesh.Grid(first, half, slices);
}

/// MuJoCo's heightfield `id`: a grid over [-rx, rx] x [-ry, ry] with heights data * elevation,
/// row 0 at -ry; texture coordinates by position.
void AddHeightfield(Mesh& mesh, const mjModel* m, int id, float per_m) {
  const int rows = m->hfield_nrow[id];
  const int cols = m->hfield_ncol[id];
  const float rx = static_cast<float>(m->hfield_size[4 * id + 0]);
  const float ry = static_cast<float>(m->hfield_size[4 * id + 1]);
  const float rz = static_cast<float>(m->hfield_size[4 * id + 2]);
  const float* data = m->hfield_data + m->hfield_adr[id];
  const float dx = 2 * rx / (cols - 1);
  const float dy = 2 * ry / (rows - 1);
  auto height = [&](int r, int c) {
    return rz * data[std::clamp(r, 0, rows - 1) * cols + std::clamp(c, 0, cols - 1)];
  };
  const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Vector3f p(-rx + c * dx, -ry + r * dy, height(r, c));
      // Normal from central differences; u along x, v along -y (image rows run south).
      const float gx = (height(r, c + 1) - height(r, c - 1)) / (2 * dx);
      const float gy = (height(r + 1, c) - height(r - 1, c)) / (2 * dy);
      const Vector3f n = Vector3f(-gx, -gy, 1).normalized();
      const Vector3f t = (Vector3f(1, 0, gx) - Vector3f(1, 0, gx).dot(n) * n).normalized();
      mesh.Add(p, n, t, -1.f, Vector2f(p.x(), -p.y()) * per_m);
    }
  }
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c + 1 < cols; ++c) {
      const std::uint32_t a = first + r * cols + c;
      mesh.Triangle(a, a + 1, a + cols + 1);
      mesh.Triangle(a, a + cols + 1, a + cols);
    }
  }
}

/// MuJoCo's mesh `id`, flat-shaded, with texture coordinates projected on the face's plane.
void AddMujocoMesh(Mesh& mesh, const mjModel* m, int id, float per_m) {
  const float* vert = m->mesh_vert + 3 * m->mesh_vertadr[id];
  const int* face = m->mesh_face + 3 * m->mesh_faceadr[id];
  for (int f = 0; f < m->mesh_facenum[id]; ++f) {
    Vector3f p[3];
    for (int k = 0; k < 3; ++k) p[k] = Eigen::Map<const Vector3f>(vert + 3 * face[3 * f + k]);
    const Vector3f cross = (p[1] - p[0]).cross(p[2] - p[0]);
    if (cross.squaredNorm() <= 0) continue;
    const Vector3f n = cross.normalized();
    const Vector3f t = AnyTangent(n);
    const Vector3f b = n.cross(t);
    std::uint32_t index[3];
    for (int k = 0; k < 3; ++k) {
      index[k] = mesh.Add(p[k], n, t, 1.f, Vector2f(p[k].dot(t), p[k].dot(b)) * per_m);
    }
    mesh.Triangle(index[0], index[1], index[2]);
  }
}

/// The triangles of geom `g` in its own frame.
Mesh GeomMesh(const mjModel* m, int g, float per_m, const HdrScene::Config& config) {
  Mesh mesh;
  const mjtNum* size = m->geom_size + 3 * g;
  const float s0 = static_cast<float>(size[0]);
  const float s1 = static_cast<float>(size[1]);
  const float s2 = static_cast<float>(size[2]);
  switch (m->geom_type[g]) {
    case mjGEOM_PLANE: {
      const float hx = s0 > 0 ? s0 : static_cast<float>(config.infinite_plane_half_m);
      const float hy = s1 > 0 ? s1 : static_cast<float>(config.infinite_plane_half_m);
      // u along x, v along -y; texture coordinates by position, so tiles line up across planes.
      AddQuad(mesh, {-hx, hy, 0}, {2 * hx, 0, 0}, {0, -2 * hy, 0}, Vector2f(-hx, -hy) * per_m,
              per_m);
      // The quad faces -z with these edges: flip it to face up.
      for (HdrVertex& v : mesh.vertices) v.normal = {0, 0, 1}, v.tangent[3] = -1.f;
      std::swap(mesh.indices[1], mesh.indices[2]);
      std::swap(mesh.indices[4], mesh.indices[5]);
      break;
    }
    case mjGEOM_BOX:
      AddBox(mesh, {s0, s1, s2}, per_m);
      break;
    case mjGEOM_SPHERE:
      AddEllipsoid(mesh, {s0, s0, s0}, config.slices, config.stacks, per_m);
      break;
    case mjGEOM_ELLIPSOID:
      AddEllipsoid(mesh, {s0, s1, s2}, config.slices, config.stacks, per_m);
      break;
    case mjGEOM_CYLINDER:
      AddTube(mesh, s0, -s1, s1, config.slices, per_m);
      AddDisc(mesh, s0, s1, true, config.slices, per_m);
      AddDisc(mesh, s0, -s1, false, config.slices, per_m);
      break;
    case mjGEOM_CAPSULE:
      AddTube(mesh, s0, -s1, s1, config.slices, per_m);
      AddDome(mesh, s0, s1, true, config.slices, config.stacks, per_m);
      AddDome(mesh, s0, -s1, false, config.slices, config.stacks, per_m);
      break;
    case mjGEOM_MESH:
      AddMujocoMesh(mesh, m, m->geom_dataid[g], per_m);
      break;
    case mjGEOM_HFIELD:
      AddHeightfield(mesh, m, m->geom_dataid[g], per_m);
      break;
    default:
      break;  // other types are not drawn
  }
  return mesh;
}

/// sRGB-encoded [0, 1] to linear.
float SrgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

/// Moves a mesh from geom `g`'s frame to the world frame; texture coordinates stay those of its
/// own frame.
void ToWorldFrame(Mesh& mesh, const mjData* d, int g) {
  const Eigen::Vector3f pos =
      Eigen::Vector3d(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2])
          .cast<float>();
  const Eigen::Matrix3f R =
      Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g)
          .cast<float>();
  for (HdrVertex& v : mesh.vertices) {
    const Vector3f p = R * Eigen::Map<const Vector3f>(v.position.data()) + pos;
    const Vector3f n = R * Eigen::Map<const Vector3f>(v.normal.data());
    const Vector3f t = R * Eigen::Map<const Vector3f>(v.tangent.data());
    v.position = {p.x(), p.y(), p.z()};
    v.normal = {n.x(), n.y(), n.z()};
    v.tangent = {t.x(), t.y(), t.z(), v.tangent[3]};
  }
}

/// Gathers the scene geom by geom: materials shared by (material, colour), static geometry in
/// batches per (material, cell), moving geometry in one batch per geom.
class SceneBuilder {
 public:
  SceneBuilder(const mjModel* m, const mjData* d, const HdrScene::Config& config)
      : m_(m), d_(d), config_(config) {}

  HdrScene Build() {
    for (int g = 0; g < m_->ngeom; ++g) AddGeom(g);
    for (const auto& [key, mesh] : static_meshes_) Append(mesh, std::get<0>(key), -1);
    return std::move(scene_);
  }

 private:
  void AddGeom(int g) {
    if (m_->geom_group[g] > 2 || m_->geom_rgba[4 * g + 3] <= 0.01f) return;
    if (m_->geom_matid[g] >= 0 && m_->mat_rgba[4 * m_->geom_matid[g] + 3] <= 0.01f) return;
    const int material = MaterialFor(g);
    const float per_m = static_cast<float>(1.0 / scene_.materials[material].tile_m);
    Mesh mesh = GeomMesh(m_, g, per_m, config_);
    if (mesh.indices.empty()) return;
    if (m_->geom_bodyid[g] != 0) {
      Append(mesh, material, g);
      return;
    }
    ToWorldFrame(mesh, d_, g);
    // Large geoms (planes, heightfields) keep a batch of their own.
    if (m_->geom_type[g] == mjGEOM_PLANE || m_->geom_type[g] == mjGEOM_HFIELD) {
      Append(mesh, material, -1);
      return;
    }
    const auto cell = [&](mjtNum x) {
      return static_cast<int>(
          std::floor(static_cast<float>(x) / static_cast<float>(config_.batch_cell_m)));
    };
    Mesh& target =
        static_meshes_[{material, cell(d_->geom_xpos[3 * g]), cell(d_->geom_xpos[3 * g + 1])}];
    const auto base = static_cast<std::uint32_t>(target.vertices.size());
    target.vertices.insert(target.vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
    for (std::uint32_t i : mesh.indices) target.indices.push_back(base + i);
  }

  /// The material of geom `g`: one per MuJoCo material, and one for the plain colour of each geom
  /// without one.
  int MaterialFor(int g) {
    const int matid = m_->geom_matid[g];
    const float* rgba = matid >= 0 ? m_->mat_rgba + 4 * matid : m_->geom_rgba + 4 * g;
    const auto key = std::make_tuple(matid, rgba[0], rgba[1], rgba[2]);
    auto [it, added] = material_of_.try_emplace(key, static_cast<int>(scene_.materials.size()));
    if (!added) return it->second;
    HdrMaterial material;
    for (int k = 0; k < 3; ++k) material.tint[k] = SrgbToLinear(rgba[k]);
    if (matid >= 0) {
      material.specular = m_->mat_specular[matid];
      const int tex = m_->mat_texid[matid];
      if (tex >= 0 && m_->tex_type[tex] == mjTEXTURE_2D) {
        material.texture = tex;
        material.texture_name = m_->names + m_->name_texadr[tex];
        // MuJoCo's renderer maps a uniform 2D texture as s = 0.5 * texrepeat * x (metres): one
        // tile over 2 / texrepeat metres. The same here, so both show the same texture.
        const double repeat = m_->mat_texrepeat[2 * matid];
        material.tile_m = repeat > 0 ? 2.0 / repeat : 2.0;
      }
    }
    scene_.materials.push_back(material);
    return it->second;
  }

  void Append(const Mesh& mesh, int material, int geom) {
    HdrBatch batch{.material = material,
                   .first = static_cast<std::uint32_t>(scene_.indices.size()),
                   .count = static_cast<std::uint32_t>(mesh.indices.size()),
                   .geom = geom};
    const auto base = static_cast<std::uint32_t>(scene_.vertices.size());
    for (const HdrVertex& v : mesh.vertices) {
      scene_.vertices.push_back(v);
      batch.bounds.extend(Eigen::Map<const Vector3f>(v.position.data()));
    }
    for (std::uint32_t i : mesh.indices) scene_.indices.push_back(base + i);
    if (batch.count > 0) scene_.batches.push_back(batch);
  }

  const mjModel* m_;
  const mjData* d_;
  const HdrScene::Config& config_;
  HdrScene scene_;
  std::map<std::tuple<int, float, float, float>, int> material_of_;  // (matid, rgb) -> index
  std::map<std::tuple<int, int, int>, Mesh> static_meshes_;          // (material, cell) -> mesh
};

}  // namespace

HdrScene BuildHdrScene(const mjModel* m, const mjData* d, const HdrScene::Config& config) {
  return SceneBuilder(m, d, config).Build();
}

}  // namespace vtrb::sim
