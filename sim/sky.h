// Daylight for the HDR renderer: the sun's direct light and an analytic sky, in photometric linear
// RGB (sim/radiance.h: Rec. 709 primaries, each channel a luminance in cd/m^2, so white light of
// luminance Y has R = G = B = Y), for any sun position: day, twilight and night.
//
// World frame: East-North-Up (x east, y north, z up), as sim::SunDirectionEnu. The model and its
// sources are described in sim/README.md ("Sky and sun for the HDR renderer").

#pragma once

#include <Eigen/Core>
#include <array>
#include <numbers>
#include <vector>

namespace vtrb::sim {

/// The sky and sun of one sun position. Immutable after construction; construction integrates the
/// sky on a 64 x 32 grid (about 0.2 ms), so build one per frame or whenever the sun moves.
///
/// - Sky (sun above about 20 deg elevation): Preetham, Shirley & Smits (1999), "A Practical
///   Analytic Model for Daylight": Perez distributions of Y, x and y with turbidity-dependent
///   coefficients, Preetham's zenith luminance (kcd/m^2, converted to cd/m^2) and chromaticity,
///   then xyY -> XYZ -> linear Rec. 709 RGB (negative channels clamped to 0).
/// - Low sun and twilight (below 20 deg, down to -18 deg and beyond): the Preetham distribution
///   (with the sun held on the horizon once it has set) is scaled so that the sky's horizontal
///   illuminance follows the clear-sky curve of USNO Circular 171 (Janiczek & DeYoung 1987), and
///   its colour is shifted blue in the blue hour; below -18 deg the scattered light keeps falling.
/// - Night: a natural night sky (airglow and starlight) and an optional urban sky glow are added
///   at every sun position.
/// - Below the horizon (direction z < 0): the uniform radiance of a Lambertian ground of albedo
///   `ground_albedo` lit by the sun and the sky: albedo * E_horizontal / pi.
/// - Sun: direct normal illuminance from a 5778 K black body scaled to the luminous solar
///   constant (128,000 lx), attenuated spectrally by Rayleigh scattering, aerosol (Angstrom law,
///   Preetham's turbidity -> beta) and ozone through the Kasten & Young (1989) air mass, faded
///   out over the refracted disc as it sets (gone below -0.833 deg).
///
/// Radiance() does not contain the sun's disc: the renderer adds the sun from SunIlluminance()
/// (a directional light, or a disc of SunDiscRadiance()).
class Sky {
 public:
  struct Config {
    /// Atmospheric turbidity of Preetham et al. (1999), in [2, 10]: 2 very clear, 3 clear (the
    /// default), 6 hazy, 10 very hazy. Sets the sky's distribution, its daytime luminance and
    /// colour, and the aerosol extinction of the sun. Below 2 the model breaks down (the Perez
    /// zenith term 1 + A exp(B) nears 0 and the sky's horizon grows without bound).
    double turbidity = 3.0;
    /// Lambertian reflectance of the ground seen below the horizon, in [0, 1] (0.2: grass, soil,
    /// asphalt; the usual value of solar engineering).
    double ground_albedo = 0.2;
    /// Luminance at the zenith of the natural moonless night sky (airglow, zodiacal light and
    /// starlight), cd/m^2, in [0, 0.01]. 2e-4 cd/m^2 is 21.8 mag/arcsec^2 (V); with its
    /// brightening to twice that at the horizon it gives 7.3e-4 lx on the ground.
    double night_sky_zenith_luminance_cd_m2 = 2.0e-4;
    /// Luminance at the zenith of artificial (urban) sky glow, cd/m^2, in [0, 1]; 0 (off) by
    /// default. Suburban skies are about 1e-3 to 3e-3, city skies 1e-2 and more (Falchi et al.
    /// 2016). It brightens to 4 times that at the horizon and has a warm (sodium/LED) colour.
    double urban_sky_glow_zenith_luminance_cd_m2 = 0.0;

    /// Throws vtrb::InputError naming the field and its allowed range.
    void Validate() const;
  };

  /// Angular radius of the sun's disc, radians (0.2666 deg).
  static constexpr double kSunAngularRadiusRad = 0.2666 * std::numbers::pi / 180.0;

  /// `to_sun_world`: direction from the ground towards the sun's centre, world frame (ENU), any
  /// length (normalised here), geometric (unrefracted) as from SunDirectionEnu. Throws
  /// vtrb::InputError when the config is out of range or `to_sun_world` is zero or not finite.
  Sky(const Eigen::Vector3d& to_sun_world, const Config& config);

  const Config& config() const { return config_; }
  /// Unit direction towards the sun's centre, world frame (ENU).
  const Eigen::Vector3d& to_sun_world() const { return to_sun_; }
  /// Geometric elevation of the sun's centre, degrees (negative below the horizon).
  double sun_elevation_deg() const { return sun_elevation_deg_; }

  /// Radiance of the sky (z >= 0) or of the ground (z < 0) seen looking along `direction_world`
  /// (world frame, any non-zero length), linear Rec. 709 RGB in cd/m^2. Excludes the sun's disc.
  Eigen::Vector3f Radiance(const Eigen::Vector3d& direction_world) const;

  /// Direct illuminance of the sun on a surface facing it (direct normal illuminance), linear RGB
  /// in lux. 0 once the refracted disc has set (sun centre below about -0.833 deg).
  Eigen::Vector3f SunIlluminance() const { return sun_illuminance_; }

  /// Mean radiance of the sun's disc (SunIlluminance without the setting fade, divided by the
  /// disc's solid angle 6.8e-5 sr), linear RGB in cd/m^2; for drawing the disc.
  Eigen::Vector3f SunDiscRadiance() const { return sun_disc_radiance_; }

  /// Illuminance of the sky alone (no sun, no ground) on an upward-facing horizontal surface:
  /// the integral of Radiance * cos(zenith angle) over the upper hemisphere, linear RGB in lux.
  Eigen::Vector3f HorizontalSkyIlluminance() const { return horizontal_sky_illuminance_; }

  /// Horizontal global illuminance: HorizontalSkyIlluminance + SunIlluminance * max(0, sun z),
  /// linear RGB in lux.
  Eigen::Vector3f HorizontalGlobalIlluminance() const;

  /// Equirectangular (latitude-longitude) table of Radiance, linear RGB cd/m^2, `width * height *
  /// 3` floats, row-major, row 0 first, channels interleaved R, G, B. Texel (column c, row r)
  /// holds the radiance at its centre:
  ///   polar angle from the zenith  theta = pi * (r + 0.5) / height   (row 0 at the zenith,
  ///                                                                   the last row at the nadir)
  ///   azimuth                      phi   = 2 pi * (c + 0.5) / width  (column 0 starts at +x,
  ///                                        east; phi grows counter-clockwise seen from above,
  ///                                        towards +y, north)
  ///   direction = (sin theta cos phi, sin theta sin phi, cos theta), world frame (ENU).
  /// A shader samples it at u = phi / (2 pi) (wrapped to [0, 1), phi = atan2(y, x)),
  /// v = theta / pi = acos(z) / pi, with v = 0 at row 0. Throws vtrb::InputError unless
  /// 1 <= width <= 16384 and 1 <= height <= 8192.
  std::vector<float> BakeLatLong(int width, int height) const;

  /// L2 spherical-harmonic coefficients of the irradiance of the sky and the ground (no sun)
  /// E(n) = integral over the sphere of Radiance(w) max(0, n . w) dw, linear RGB in lux
  /// (Ramamoorthi & Hanrahan 2001: the radiance projected on the real SH basis, band l multiplied
  /// by the clamped-cosine factor pi, 2 pi / 3, pi / 4). Index i = l (l + 1) + m; evaluate with
  /// EvaluateIrradianceSh.
  const std::array<Eigen::Vector3f, 9>& IrradianceSh() const { return irradiance_sh_; }

 private:
  // A direction of the grid the constructor integrates over, with the unscaled Preetham sky's
  // luminance and chromaticity there.
  struct SkyCell {
    Eigen::Vector3d direction;
    double luminance;
    double x;
    double y;
  };
  // The constructor's parts, in order: the sun's disc and illuminance; the sky's distribution
  // (returns the zenith's chromaticity); the grid (and Preetham's horizontal illuminance); the
  // twilight scale of its luminance; the sky's illuminance, the ground and the irradiance SH.
  void SetSun();
  Eigen::Vector2d SetDistribution();
  std::vector<SkyCell> EvaluateGrid(double& preetham_horizontal_lx) const;
  double TwilightScale(double preetham_horizontal_lx) const;
  void IntegrateLight(const std::vector<SkyCell>& cells, double scale);
  // Sky radiance (z >= 0, unit direction), RGB cd/m^2, before the night and urban glow terms.
  Eigen::Vector3d ScatteredSkyRadiance(const Eigen::Vector3d& direction) const;
  // Night sky and urban glow at height `z` (unit direction's z >= 0), RGB cd/m^2.
  Eigen::Vector3d NightRadiance(double z) const;

  Config config_;
  Eigen::Vector3d to_sun_;
  double sun_elevation_deg_ = 0.0;
  // Sun direction the sky's distribution is evaluated with (held on the horizon below it).
  Eigen::Vector3d distribution_sun_;
  // Perez coefficients A..E for Y, x, y.
  std::array<double, 5> perez_Y_{};
  std::array<double, 5> perez_x_{};
  std::array<double, 5> perez_y_{};
  // Value at the zenith divided by the Perez function at the zenith, for Y (cd/m^2, scaled), x, y.
  double Y_over_zenith_perez_ = 0.0;
  double x_over_zenith_perez_ = 0.0;
  double y_over_zenith_perez_ = 0.0;
  // Blue-hour shift of the chromaticity (added to x and y).
  double x_shift_ = 0.0;
  double y_shift_ = 0.0;

  Eigen::Vector3f sun_illuminance_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f sun_disc_radiance_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f horizontal_sky_illuminance_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f ground_radiance_ = Eigen::Vector3f::Zero();
  std::array<Eigen::Vector3f, 9> irradiance_sh_{};
};

/// Irradiance (lux, linear RGB) on a surface of unit normal `normal` (world frame) from the
/// coefficients of Sky::IrradianceSh:
///   E(n) = sum_i sh[i] * Y_i(n), with n = (x, y, z) and the real SH basis
///   Y_0 = 0.282095                          Y_4 = 1.092548 x y
///   Y_1 = 0.488603 y                        Y_5 = 1.092548 y z
///   Y_2 = 0.488603 z                        Y_6 = 0.315392 (3 z^2 - 1)
///   Y_3 = 0.488603 x                        Y_7 = 1.092548 x z
///                                           Y_8 = 0.546274 (x^2 - y^2)
/// (the coefficients already carry the factors pi, 2 pi / 3, pi / 4; a shader computes the same
/// sum with these constants). `normal` is normalised here. Results can dip slightly below 0 for
/// normals facing away from all light; the renderer clamps.
Eigen::Vector3f EvaluateIrradianceSh(const std::array<Eigen::Vector3f, 9>& sh,
                                     const Eigen::Vector3d& normal);

}  // namespace vtrb::sim
