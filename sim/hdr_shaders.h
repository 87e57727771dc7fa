// GLSL 3.30 sources of the HDR renderer (sim/hdr_renderer.cc). Units: radiance in cd/m^2 per
// channel, illuminance in lux, intensities in candela, distances in metres, world frame (ENU).

#pragma once

namespace vtrb::sim::shaders {

/// Functions shared by the surface and the sky passes: sky irradiance, phase function, spotlights
/// and the light that fog scatters out of the headlight beams.
inline constexpr const char* kCommon = R"glsl(
#version 330 core
const float kPi = 3.14159265358979;
const int kMaxSpots = 12;

// Sky irradiance in L2 spherical harmonics (sim/sky.h, EvaluateIrradianceSh).
uniform vec3 u_sky_sh[9];
// Spotlights: the first u_headlight_count are the headlights.
uniform int u_spot_count;
uniform int u_headlight_count;
uniform vec3 u_spot_position[kMaxSpots];
uniform vec3 u_spot_axis[kMaxSpots];
uniform vec3 u_spot_cd[kMaxSpots];        // luminous intensity on the axis, candela (RGB)
uniform float u_spot_cos_cutoff[kMaxSpots];
uniform float u_spot_exponent[kMaxSpots];
// Sun and fog.
uniform vec3 u_to_sun;
uniform vec3 u_sun_lux;                   // direct normal illuminance at the scene
uniform float u_fog_density;              // extinction per metre, 0: clear
uniform float u_fog_g;                    // Henyey-Greenstein asymmetry
uniform vec3 u_fog_ambient;               // radiance of the diffuse light the fog scatters
uniform vec3 u_eye;

vec3 SkyIrradiance(vec3 n) {
  vec3 e = u_sky_sh[0] * 0.282095
         + u_sky_sh[1] * (0.488603 * n.y) + u_sky_sh[2] * (0.488603 * n.z)
         + u_sky_sh[3] * (0.488603 * n.x)
         + u_sky_sh[4] * (1.092548 * n.x * n.y) + u_sky_sh[5] * (1.092548 * n.y * n.z)
         + u_sky_sh[6] * (0.315392 * (3.0 * n.z * n.z - 1.0))
         + u_sky_sh[7] * (1.092548 * n.x * n.z)
         + u_sky_sh[8] * (0.546274 * (n.x * n.x - n.y * n.y));
  return max(e, vec3(0.0));
}

float PhaseHg(float cos_theta, float g) {
  float g2 = g * g;
  return (1.0 - g2) / (4.0 * kPi * pow(1.0 + g2 - 2.0 * g * cos_theta, 1.5));
}

// Intensity of spot i towards the unit direction `out_dir` leaving the lamp, candela.
vec3 SpotIntensity(int i, vec3 out_dir) {
  float c = dot(out_dir, u_spot_axis[i]);
  float cutoff = u_spot_cos_cutoff[i];
  if (c <= cutoff) return vec3(0.0);
  // The beam's edge softens over the last few degrees before the cutoff.
  float edge = clamp((c - cutoff) / 0.05, 0.0, 1.0);
  return u_spot_cd[i] * pow(c, u_spot_exponent[i]) * edge * edge;
}

// Fog: the headlight beams' light scattered towards the camera along the ray from the eye along
// `dir` up to `length` metres (single scattering, 16 steps over the first 40 m).
vec3 HeadlightInScatter(vec3 dir, float length) {
  if (u_fog_density <= 0.0 || u_headlight_count == 0) return vec3(0.0);
  const int kSteps = 16;
  float span = min(length, 40.0);
  float ds = span / float(kSteps);
  vec3 sum = vec3(0.0);
  for (int s = 0; s < kSteps; ++s) {
    float t = (float(s) + 0.5) * ds;
    vec3 p = u_eye + dir * t;
    for (int i = 0; i < u_headlight_count; ++i) {
      vec3 from_lamp = p - u_spot_position[i];
      float d2 = max(dot(from_lamp, from_lamp), 0.04);
      float d = sqrt(d2);
      vec3 l = from_lamp / d;
      sum += SpotIntensity(i, l) / d2 * exp(-u_fog_density * (d + t)) * PhaseHg(dot(l, -dir), u_fog_g);
    }
  }
  return sum * u_fog_density * ds;
}

// The fog between the eye and a point `dist` metres along `dir`: what reaches the eye of
// `radiance`, plus the sun's, the sky's and the headlights' light scattered into the ray.
vec3 ThroughFog(vec3 radiance, vec3 dir, float dist, float transmittance) {
  vec3 scattered = (1.0 - transmittance) *
                   (u_fog_ambient + u_sun_lux * PhaseHg(dot(dir, u_to_sun), u_fog_g));
  return radiance * transmittance + scattered + HeadlightInScatter(dir, dist);
}
)glsl";

/// Surfaces: vertex stage.
inline constexpr const char* kSurfaceVertex = R"glsl(
#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_tangent;
layout(location = 3) in vec2 a_uv;
uniform mat4 u_model;            // geom frame to world
uniform mat3 u_model_rotation;
uniform mat4 u_view_projection;  // world to clip
out vec3 v_world;
out vec3 v_normal;
out vec4 v_tangent;
out vec2 v_uv;
invariant gl_Position;  // the same depths as the depth pre-pass
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = u_model_rotation * a_normal;
  v_tangent = vec4(u_model_rotation * a_tangent.xyz, a_tangent.w);
  v_uv = a_uv;
  gl_Position = u_view_projection * world;
}
)glsl";

/// Surfaces: fragment stage (appended to kCommon).
inline constexpr const char* kSurfaceFragment = R"glsl(
in vec3 v_world;
in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_uv;
layout(location = 0) out vec4 o_radiance;  // rgb: radiance; a: depth along the optical axis

uniform sampler2D u_albedo;        // sRGB texture: linear reflectance when sampled
uniform sampler2D u_relief;        // rg: tangent-space normal x, y; b: roughness
uniform sampler2D u_horizon_a;     // sines of the relief's horizons in directions 0 to 3, and 4
uniform sampler2D u_horizon_b;     // to 7 (sim/relief_horizon.h), through their nearest mip level
uniform bool u_has_texture;
uniform bool u_has_relief;
uniform float u_texture_size;      // texels across the albedo and relief maps
uniform vec3 u_tint;               // linear factor on the albedo
uniform float u_roughness;         // perceptual roughness; GGX alpha = roughness^2
uniform float u_specular;          // weight of the dielectric specular lobe
uniform vec3 u_forward;            // optical axis of the eye
uniform bool u_sun_on;
uniform sampler2DShadow u_shadow_map;      // near cascade
uniform mat4 u_shadow_matrix;              // world to its texture coordinates and depth
uniform sampler2DShadow u_far_shadow_map;  // far cascade
uniform mat4 u_far_shadow_matrix;
uniform float u_shadow_texel_m;    // and in metres, near
uniform float u_far_shadow_texel_m;  // far

// A bilinear percentage-closer tap (the comparisons of 2 x 2 texels, weighted) of a shadow map;
// -1 outside the map.
float ShadowTaps(sampler2DShadow map, mat4 to_map, vec3 p) {
  vec4 s = to_map * vec4(p, 1.0);
  if (s.x <= 0.0 || s.y <= 0.0 || s.x >= 1.0 || s.y >= 1.0) return -1.0;
  return texture(map, s.xyz);
}

// Share of the sun that reaches the point: the near shadow map, else the far one, else all.
float SunVisibility(vec3 world, vec3 n_geo) {
  float lit = ShadowTaps(u_shadow_map, u_shadow_matrix, world + n_geo * (1.5 * u_shadow_texel_m));
  if (lit >= 0.0) return lit;
  lit = ShadowTaps(u_far_shadow_map, u_far_shadow_matrix,
                   world + n_geo * u_far_shadow_texel_m);
  return lit >= 0.0 ? lit : 1.0;
}

// Self-shadowing of the relief: the share of a light from `l` (its unit direction in tangent
// space) that clears the texel's horizon in the light's azimuth, interpolated between the two
// nearest of the eight directions (`horizon_a`, `horizon_b`: the texel's horizon maps). The
// light fades in over 0.035 in sine (2 degrees at the horizon, about four times the sun's disc)
// either side of the horizon, which also covers the maps' 8-bit steps.
float ReliefVisibility(vec3 l, vec4 horizon_a, vec4 horizon_b) {
  if (l.z <= 0.0) return 0.0;
  // The azimuth in directions, [0, 8): a "diamond angle", exact at every direction and monotonic
  // between them (no arc tangent).
  float manhattan = abs(l.x) + abs(l.y);
  float k = 0.0;
  if (manhattan > 1e-6) {
    float d = l.y / manhattan;  // -1 to 1
    k = l.x >= 0.0 ? (d >= 0.0 ? 2.0 * d : 8.0 + 2.0 * d) : 4.0 - 2.0 * d;
    k = mod(k, 8.0);
  }
  // Hat weights of the directions: 1 - the cyclic distance to k, at least 0.
  vec4 weight_a = max(1.0 - abs(mod(vec4(0.0, 1.0, 2.0, 3.0) - k + 4.0, 8.0) - 4.0), 0.0);
  vec4 weight_b = max(1.0 - abs(mod(vec4(4.0, 5.0, 6.0, 7.0) - k + 4.0, 8.0) - 4.0), 0.0);
  float horizon = dot(horizon_a, weight_a) + dot(horizon_b, weight_b);
  const float kSoft = 0.035;
  return smoothstep(horizon - kSoft, horizon + kSoft, l.z);
}

// Reflected radiance per unit irradiance from direction l towards v: Lambert plus GGX specular
// (Smith height-correlated visibility, Schlick Fresnel on F0 = 0.04).
vec3 Brdf(vec3 albedo, vec3 n, vec3 v, vec3 l, float roughness) {
  vec3 h = normalize(v + l);
  float nv = max(dot(n, v), 1e-4);
  float nl = max(dot(n, l), 1e-4);
  float nh = max(dot(n, h), 0.0);
  float a = max(roughness * roughness, 0.02);
  float a2 = a * a;
  float dn = nh * nh * (a2 - 1.0) + 1.0;
  float d = a2 / (kPi * dn * dn);
  float gv = nl * sqrt(nv * nv * (1.0 - a2) + a2);
  float gl = nv * sqrt(nl * nl * (1.0 - a2) + a2);
  float vis = 0.5 / (gv + gl);
  float x = 1.0 - max(dot(v, h), 0.0);
  float x2 = x * x;
  float f = 0.04 + 0.96 * x2 * x2 * x;
  return albedo / kPi + vec3(u_specular * d * vis * f);
}

void main() {
  // Surface frame and shading normal (the relief's normal map).
  vec3 to_eye = u_eye - v_world;
  float dist = length(to_eye);
  vec3 v = to_eye / dist;
  vec3 n_geo = normalize(v_normal);
  if (dot(n_geo, v) < 0.0) n_geo = -n_geo;  // seen from behind (thin or open geoms)
  vec3 t = normalize(v_tangent.xyz - dot(v_tangent.xyz, n_geo) * n_geo);
  vec3 b = v_tangent.w * cross(n_geo, t);
  vec3 n = n_geo;
  float roughness = u_roughness;
  // The pixel's footprint on the texture: up to four taps along its long axis, each filtered
  // over its short axis (an anisotropic filter; llvmpipe's own is far slower).
  vec2 du = dFdx(v_uv);
  vec2 dv = dFdy(v_uv);
  float lu = length(du) * u_texture_size;
  float lv = length(dv) * u_texture_size;
  vec2 major = lu > lv ? du : dv;
  float long_axis = max(lu, lv);
  float short_axis = max(min(lu, lv), 1e-6);
  int taps = int(clamp(ceil(long_axis / short_axis), 1.0, 2.0));
  float lod = max(log2(max(long_axis / float(taps), short_axis)), 0.0);
  vec3 albedo = u_tint;
  vec4 horizon_a = vec4(0.0);
  vec4 horizon_b = vec4(0.0);
  if (u_has_texture) {
    vec3 sum = vec3(0.0);
    vec4 relief = vec4(0.0);
    for (int i = 0; i < taps; ++i) {
      vec2 uv = v_uv + major * ((float(i) + 0.5) / float(taps) - 0.5);
      sum += textureLod(u_albedo, uv, lod).rgb;
      if (u_has_relief) relief += textureLod(u_relief, uv, lod);
    }
    albedo *= sum / float(taps);
    if (u_has_relief) {
      relief /= float(taps);
      float nz = sqrt(max(1.0 - dot(relief.xy, relief.xy), 0.0));
      n = normalize(t * relief.x + b * relief.y + n_geo * nz);
      roughness = relief.z;
      horizon_a = textureLod(u_horizon_a, v_uv, lod);
      horizon_b = textureLod(u_horizon_b, v_uv, lod);
    }
  }

  // Sky light by the normal's direction.
  vec3 radiance = albedo / kPi * SkyIrradiance(n);

  // The sun: shadow map and the relief's own shadows.
  if (u_sun_on && dot(n_geo, u_to_sun) > 0.0) {
    float cos_i = dot(n, u_to_sun);
    if (cos_i > 0.0) {
      float visible = SunVisibility(v_world, n_geo);
      if (u_has_relief && visible > 0.0) {
        visible *= ReliefVisibility(vec3(dot(u_to_sun, t), dot(u_to_sun, b), dot(u_to_sun, n_geo)),
                                    horizon_a, horizon_b);
      }
      radiance += visible * u_sun_lux * cos_i * Brdf(albedo, n, v, u_to_sun, roughness);
    }
  }

  // Headlights and street lamps: intensity over distance squared.
  for (int i = 0; i < u_spot_count; ++i) {
    vec3 to_lamp = u_spot_position[i] - v_world;
    float d2 = max(dot(to_lamp, to_lamp), 1e-4);
    vec3 l = to_lamp * inversesqrt(d2);
    float cos_i = dot(n, l);
    if (cos_i <= 0.0 || dot(n_geo, l) <= 0.0) continue;
    vec3 intensity = SpotIntensity(i, -l);
    if (intensity == vec3(0.0)) continue;
    float path = u_fog_density > 0.0 ? exp(-u_fog_density * sqrt(d2)) : 1.0;
    // The headlights graze the ground near the vehicle: the relief shadows their light too.
    if (u_has_relief && i < u_headlight_count) {
      path *= ReliefVisibility(vec3(dot(l, t), dot(l, b), dot(l, n_geo)), horizon_a, horizon_b);
    }
    radiance += intensity * (path * cos_i / d2) * Brdf(albedo, n, v, l, roughness);
  }

  // Fog between the surface and the eye.
  if (u_fog_density > 0.0) {
    radiance = ThroughFog(radiance, -v, dist, exp(-u_fog_density * dist));
  }
  o_radiance = vec4(radiance, dot(v_world - u_eye, u_forward));
}
)glsl";

/// Depth only: the sun's shadow map, and each eye's depth pre-pass (so that every pixel is shaded
/// once).
inline constexpr const char* kShadowVertex = R"glsl(
#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_view_projection;
invariant gl_Position;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  gl_Position = u_view_projection * world;
}
)glsl";

inline constexpr const char* kShadowFragment = R"glsl(
#version 330 core
void main() {}
)glsl";

/// The sky behind everything: one triangle over the screen at the far plane.
inline constexpr const char* kSkyVertex = R"glsl(
#version 330 core
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  gl_Position = vec4(p, 1.0, 1.0);
}
)glsl";

/// Sky: fragment stage (appended to kCommon).
inline constexpr const char* kSkyFragment = R"glsl(
layout(location = 0) out vec4 o_radiance;
uniform sampler2D u_sky;            // lat-long radiance: row 0 the zenith, column 0 east
uniform mat3 u_camera_to_world;     // vision frame (x right, y down, z forward) to world
uniform vec4 u_intrinsics;          // fu, fv, cu, cv (pixels; pixel (0, 0)'s centre at 0, 0)
uniform float u_image_height;
uniform float u_fog_layer_m;        // the sky is seen through a fog layer this thick

void main() {
  // The pixel's ray.
  float u = gl_FragCoord.x - 0.5;
  float row = u_image_height - gl_FragCoord.y - 0.5;
  vec3 ray = vec3((u - u_intrinsics.z) / u_intrinsics.x, (row - u_intrinsics.w) / u_intrinsics.y, 1.0);
  vec3 dir = normalize(u_camera_to_world * ray);
  // The sky's radiance in that direction.
  float azimuth = atan(dir.y, dir.x);
  float zenith = acos(clamp(dir.z, -1.0, 1.0));
  vec2 tc = vec2(fract(azimuth / (2.0 * kPi)), zenith / kPi);
  vec3 radiance = texture(u_sky, tc).rgb;
  // Through the fog layer (and the headlights' beams in it).
  if (u_fog_density > 0.0) {
    float depth = u_fog_density * u_fog_layer_m / max(dir.z, 1e-3);
    radiance = ThroughFog(radiance, dir, 1e4, dir.z > 0.0 ? exp(-depth) : 0.0);
  }
  o_radiance = vec4(radiance, -1.0);
}
)glsl";

}  // namespace vtrb::sim::shaders
