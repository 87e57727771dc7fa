#include "sim/sky.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "robot/util/check.h"
#include "robot/util/input_error.h"
#include "sim/sensor_math.h"

namespace vtrb::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

// Luminous solar constant: illuminance of the sun at 1 AU outside the atmosphere, lux (IES: 127.5
// klx; Darula, Kittler & Gueymard 2005: 133.8 klx).
constexpr double kLuminousSolarConstantLx = 128000.0;
// The extraterrestrial sun's spectrum is taken as a black body at this temperature, kelvin.
constexpr double kSunTemperatureK = 5778.0;
// Ozone column (atm-cm, 350 Dobson units) and the height of the ozone layer's peak (km).
constexpr double kOzoneColumnAtmCm = 0.35;
constexpr double kOzoneLayerHeightKm = 22.0;
constexpr double kEarthRadiusKm = 6371.0;
// Angstrom exponent of the aerosol extinction (Preetham et al. 1999, Appendix A.3).
constexpr double kAngstromAlpha = 1.3;

// Below this sun elevation (deg) the sky's luminance is blended towards the clear-sky curve of
// USNO Circular 171; the blend weight is smoothstep(0, kPreethamFromElevationDeg, elevation).
constexpr double kPreethamFromElevationDeg = 20.0;
// The sky's scattered light may not fall below this share of the reference global illuminance.
constexpr double kMinSkyShareOfReference = 0.25;
// Blue hour: the chromaticity is shifted so that the zenith reaches this (x, y) once the sun is
// kBlueHourFullDeg below the horizon; no shift above kBlueHourStartDeg.
constexpr double kBlueHourX = 0.225;
constexpr double kBlueHourY = 0.230;
constexpr double kBlueHourStartDeg = 2.0;
constexpr double kBlueHourFullDeg = -4.0;
// Chromaticities (x, y) of the natural night sky (airglow lines 557.7/589/630 nm and starlight:
// slightly warm-green of white) and of urban sky glow (a sodium and LED mix, about 2500 K).
constexpr double kNightX = 0.330;
constexpr double kNightY = 0.350;
constexpr double kUrbanGlowX = 0.470;
constexpr double kUrbanGlowY = 0.410;
// Brightening at the horizon relative to the zenith: L(z) = L_zenith (1 + k (1 - z)^2).
constexpr double kNightHorizonBrightening = 1.0;
constexpr double kUrbanGlowHorizonBrightening = 3.0;

// Integration grid over the upper hemisphere: bands of equal height in z = cos(theta) (so of
// equal solid angle), times azimuth steps; midpoint rule.
constexpr int kGridBands = 32;
constexpr int kGridAzimuths = 64;
constexpr double kCellSolidAngle = (1.0 / kGridBands) * (2.0 * kPi / kGridAzimuths);

// Real SH basis constants (l = 0, 1, 2) and the clamped-cosine band factors.
constexpr double kSh0 = 0.282095;   // 1 / (2 sqrt(pi))
constexpr double kSh1 = 0.488603;   // sqrt(3 / (4 pi))
constexpr double kSh2 = 1.092548;   // sqrt(15 / (4 pi))
constexpr double kSh20 = 0.315392;  // sqrt(5 / (16 pi))
constexpr double kSh22 = 0.546274;  // sqrt(15 / (16 pi))
constexpr std::array<double, 3> kCosineBand{kPi, 2.0 * kPi / 3.0, kPi / 4.0};

using Perez = std::array<double, 5>;  // A, B, C, D, E

void Require(bool ok, const std::string& field, const std::string& allowed) {
  if (!ok) throw InputError("sky: " + field + " must be " + allowed);
}

// Perez et al. (1993) distribution F(theta, gamma) = (1 + A exp(B / cos theta)) (1 + C exp(D
// gamma) + E cos^2 gamma); `cos_theta` of the viewing direction (>= 0), `gamma` the angle to the
// sun, radians.
double PerezF(const Perez& p, double cos_theta, double gamma) {
  const double cos_gamma = std::cos(gamma);
  return (1.0 + p[0] * std::exp(p[1] / std::max(cos_theta, 1e-6))) *
         (1.0 + p[2] * std::exp(p[3] * gamma) + p[4] * cos_gamma * cos_gamma);
}

// Preetham et al. (1999), Appendix A.2: Perez coefficients as linear functions of turbidity.
Perez LuminanceCoefficients(double t) {
  return {0.1787 * t - 1.4630, -0.3554 * t + 0.4275, -0.0227 * t + 5.3251, 0.1206 * t - 2.5771,
          -0.0670 * t + 0.3703};
}
Perez XCoefficients(double t) {
  return {-0.0193 * t - 0.2592, -0.0665 * t + 0.0008, -0.0004 * t + 0.2125, -0.0641 * t - 0.8989,
          -0.0033 * t + 0.0452};
}
Perez YCoefficients(double t) {
  return {-0.0167 * t - 0.2608, -0.0950 * t + 0.0092, -0.0079 * t + 0.2102, -0.0441 * t - 1.6537,
          -0.0109 * t + 0.0529};
}

// Preetham's zenith luminance, cd/m^2 (the formula gives kcd/m^2); sun zenith angle in radians.
double ZenithLuminance(double t, double sun_zenith) {
  const double chi = (4.0 / 9.0 - t / 120.0) * (kPi - 2.0 * sun_zenith);
  return 1000.0 * ((4.0453 * t - 4.9710) * std::tan(chi) - 0.2155 * t + 2.4192);
}

// Preetham's zenith chromaticity: [T^2 T 1] M [theta^3 theta^2 theta 1]^T.
double ZenithChromaticity(const std::array<std::array<double, 4>, 3>& m, double t,
                          double sun_zenith) {
  const double s = sun_zenith;
  const std::array<double, 4> powers{s * s * s, s * s, s, 1.0};
  const std::array<double, 3> turbidity{t * t, t, 1.0};
  double value = 0.0;
  for (int row = 0; row < 3; ++row) {
    double dot = 0.0;
    for (int col = 0; col < 4; ++col) dot += m[row][col] * powers[col];
    value += turbidity[row] * dot;
  }
  return value;
}
constexpr std::array<std::array<double, 4>, 3> kZenithX{{{0.00166, -0.00375, 0.00209, 0.0},
                                                         {-0.02903, 0.06377, -0.03202, 0.00394},
                                                         {0.11693, -0.21196, 0.06052, 0.25886}}};
constexpr std::array<std::array<double, 4>, 3> kZenithY{{{0.00275, -0.00610, 0.00317, 0.0},
                                                         {-0.04214, 0.08970, -0.04153, 0.00516},
                                                         {0.15346, -0.26756, 0.06670, 0.26688}}};

// CIE XYZ to linear Rec. 709 RGB (D65 white). A colour outside the Rec. 709 gamut (the low sun's
// deep orange) is desaturated towards white of the same luminance until its smallest channel is 0,
// so that the luminance is kept.
Eigen::Vector3d XyzToRgb(const Eigen::Vector3d& xyz) {
  const Eigen::Vector3d rgb(3.2404542 * xyz.x() - 1.5371385 * xyz.y() - 0.4985314 * xyz.z(),
                            -0.9692660 * xyz.x() + 1.8760108 * xyz.y() + 0.0415560 * xyz.z(),
                            0.0556434 * xyz.x() - 0.2040259 * xyz.y() + 1.0572252 * xyz.z());
  const double luminance = xyz.y();
  if (luminance <= 0.0) return Eigen::Vector3d::Zero();
  const double lowest = rgb.minCoeff();
  if (lowest >= 0.0) return rgb;
  const Eigen::Vector3d white = Eigen::Vector3d::Constant(luminance);
  return white + (rgb - white) * (luminance / (luminance - lowest));
}

// Chromaticity (x, y) and luminance Y (cd/m^2 or lux) to linear Rec. 709 RGB.
Eigen::Vector3d XyYToRgb(double x, double y, double luminance) {
  const double safe_y = std::max(y, 1e-6);
  return XyzToRgb({x / safe_y * luminance, luminance, (1.0 - x - y) / safe_y * luminance});
}

// Clear-sky horizontal global illuminance (sun and sky), lux, by geometric sun elevation (deg):
// the fit of Janiczek & DeYoung (1987), USNO Circular 171, to Brown (1952):
// log10 E = c0 + c1 x + c2 x^2 + c3 x^3, x = elevation / 90, in six elevation ranges. Below -18
// deg it is continued with its logarithmic slope there (0.217 decades per degree).
double ReferenceGlobalIlluminanceLx(double elevation_deg) {
  struct Range {
    double from_deg;
    std::array<double, 4> c;
  };
  static constexpr std::array<Range, 6> kRanges{{{20.0, {3.74, 3.97, -4.07, 1.47}},
                                                 {5.0, {3.05, 13.28, -45.98, 64.33}},
                                                 {-0.8, {2.88, 22.26, -207.64, 1034.30}},
                                                 {-5.0, {2.88, 21.81, -258.11, -858.36}},
                                                 {-12.0, {2.70, 12.17, -431.69, -1899.83}},
                                                 {-18.0, {13.84, 262.72, 1447.42, 2797.93}}}};
  const double h = std::min(elevation_deg, 90.0);
  for (const Range& range : kRanges) {
    if (h >= range.from_deg) {
      const double x = h / 90.0;
      const auto& c = range.c;
      return std::pow(10.0, c[0] + x * (c[1] + x * (c[2] + x * c[3])));
    }
  }
  // Below -18 deg: continue log10 E linearly with the last range's slope at -18 deg.
  const auto& c = kRanges.back().c;
  const double x = -18.0 / 90.0;
  const double log_at = c[0] + x * (c[1] + x * (c[2] + x * c[3]));
  const double slope_per_deg = (c[1] + x * (2.0 * c[2] + 3.0 * x * c[3])) / 90.0;
  return std::pow(10.0, log_at + slope_per_deg * (h + 18.0));
}

// Atmospheric refraction (deg) of a body at geometric elevation `elevation_deg` (Saemundsson
// 1986, standard atmosphere): 0.48 deg at the horizon, 0.57 deg at -0.6 deg.
double RefractionDeg(double elevation_deg) {
  const double h = std::clamp(elevation_deg, -2.0, 89.0);
  return std::max(0.0, 1.02 / std::tan((h + 10.3 / (h + 5.11)) * kDegToRad) / 60.0);
}

// Relative optical air mass at apparent elevation `apparent_deg` (Kasten & Young 1989).
double KastenYoungAirMass(double apparent_deg) {
  const double h = std::max(apparent_deg, 0.0);
  return 1.0 / (std::sin(h * kDegToRad) + 0.50572 * std::pow(h + 6.07995, -1.6364));
}

// Air mass of the ozone layer (a thin shell at kOzoneLayerHeightKm).
double OzoneAirMass(double apparent_deg) {
  const double ratio = kOzoneLayerHeightKm / kEarthRadiusKm;
  const double s = std::sin(std::max(apparent_deg, 0.0) * kDegToRad);
  return (1.0 + ratio) / std::sqrt(s * s + 2.0 * ratio);
}

// Fraction of the sun's disc above the horizon, its centre at geometric elevation
// `elevation_deg`. The almanac convention: 34 arcmin of refraction at the horizon, so the upper
// limb sets at -0.833 deg and half the disc is up at -0.567 deg.
double VisibleDiscFraction(double elevation_deg) {
  constexpr double kHorizonRefractionDeg = 34.0 / 60.0;
  const double apparent_deg = elevation_deg + kHorizonRefractionDeg;
  const double d = apparent_deg * kDegToRad / Sky::kSunAngularRadiusRad;
  if (d >= 1.0) return 1.0;
  if (d <= -1.0) return 0.0;
  // Area of the circular segment below the horizon, over the disc's area.
  return 1.0 - (std::acos(d) - d * std::sqrt(1.0 - d * d)) / kPi;
}

// Piecewise Gaussian of the CIE colour-matching-function fits.
double Lobe(double lambda, double mean, double sigma_below, double sigma_above) {
  const double t = (lambda - mean) / (lambda < mean ? sigma_below : sigma_above);
  return std::exp(-0.5 * t * t);
}

// CIE 1931 2-degree colour-matching functions, multi-lobe fit of Wyman, Sloan & Shirley (2013);
// wavelength in nm.
Eigen::Vector3d ColourMatching(double lambda) {
  return {1.056 * Lobe(lambda, 599.8, 37.9, 31.0) + 0.362 * Lobe(lambda, 442.0, 16.0, 26.7) -
              0.065 * Lobe(lambda, 501.1, 20.4, 26.2),
          0.821 * Lobe(lambda, 568.8, 46.9, 40.5) + 0.286 * Lobe(lambda, 530.9, 16.3, 31.1),
          1.217 * Lobe(lambda, 437.0, 11.8, 36.0) + 0.681 * Lobe(lambda, 459.0, 26.0, 13.8)};
}

// Direct normal illuminance of the sun (CIE XYZ, lux) through `air_mass` of Rayleigh and aerosol
// and `ozone_air_mass` of ozone, for turbidity `t`; before the disc's setting fade.
Eigen::Vector3d SunDirectNormalXyz(double air_mass, double ozone_air_mass, double t) {
  // Aerosol: Angstrom turbidity beta from Preetham's turbidity (Appendix A.3).
  const double beta = 0.04608 * t - 0.04586;
  Eigen::Vector3d outside = Eigen::Vector3d::Zero();
  Eigen::Vector3d ground = Eigen::Vector3d::Zero();
  for (double lambda = 380.0; lambda <= 780.0; lambda += 5.0) {
    const double um = lambda / 1000.0;
    // Black-body spectrum (relative), Planck's law with c2 = 14388 um K.
    const double planck = 1.0 / (std::pow(um, 5) * std::expm1(14388.0 / (um * kSunTemperatureK)));
    // Optical depths at zenith: Rayleigh (Leckner 1978), aerosol, ozone (a Gaussian fit of the
    // Chappuis band, 0.13 per atm-cm at 600 nm).
    const double rayleigh = 0.008735 * std::pow(um, -4.08);
    const double aerosol = beta * std::pow(um, -kAngstromAlpha);
    const double ozone_k = 0.13 * std::exp(-0.5 * std::pow((lambda - 600.0) / 60.0, 2));
    const double transmittance =
        std::exp(-air_mass * (rayleigh + aerosol) - ozone_air_mass * ozone_k * kOzoneColumnAtmCm);
    const Eigen::Vector3d cmf = ColourMatching(lambda);
    outside += planck * cmf;
    ground += planck * transmittance * cmf;
  }
  return ground * (kLuminousSolarConstantLx / outside.y());
}

// Real SH basis (l <= 2) at unit direction d; index l (l + 1) + m.
std::array<double, 9> ShBasis(const Eigen::Vector3d& d) {
  const double x = d.x();
  const double y = d.y();
  const double z = d.z();
  return {kSh0,
          kSh1 * y,
          kSh1 * z,
          kSh1 * x,
          kSh2 * x * y,
          kSh2 * y * z,
          kSh20 * (3.0 * z * z - 1.0),
          kSh2 * x * z,
          kSh22 * (x * x - y * y)};
}

Eigen::Vector3f ToFloat(const Eigen::Vector3d& v) { return v.cast<float>(); }

}  // namespace

void Sky::Config::Validate() const {
  Require(turbidity >= 2.0 && turbidity <= 10.0, "turbidity", "in [2, 10]");
  Require(ground_albedo >= 0.0 && ground_albedo <= 1.0, "ground_albedo", "in [0, 1]");
  Require(night_sky_zenith_luminance_cd_m2 >= 0.0 && night_sky_zenith_luminance_cd_m2 <= 0.01,
          "night_sky_zenith_luminance_cd_m2", "in [0, 0.01] cd/m^2");
  Require(
      urban_sky_glow_zenith_luminance_cd_m2 >= 0.0 && urban_sky_glow_zenith_luminance_cd_m2 <= 1.0,
      "urban_sky_glow_zenith_luminance_cd_m2", "in [0, 1] cd/m^2");
}

Sky::Sky(const Eigen::Vector3d& to_sun_world, const Config& config) : config_(config) {
  config_.Validate();
  Require(to_sun_world.allFinite() && to_sun_world.squaredNorm() > 0.0, "to_sun_world",
          "a finite, non-zero vector");
  to_sun_ = to_sun_world.normalized();
  sun_elevation_deg_ = std::asin(std::clamp(to_sun_.z(), -1.0, 1.0)) * kRadToDeg;
  SetSun();
  const Eigen::Vector2d zenith_xy = SetDistribution();
  double preetham_horizontal_lx = 0.0;
  const std::vector<SkyCell> cells = EvaluateGrid(preetham_horizontal_lx);
  const double scale = TwilightScale(preetham_horizontal_lx);
  Y_over_zenith_perez_ *= scale;

  // Blue hour: shift every direction's chromaticity so that the zenith moves to the blue-hour
  // chromaticity as the sun sinks from +2 to -4 deg.
  const double blue = 1.0 - SmoothStep(kBlueHourFullDeg, kBlueHourStartDeg, sun_elevation_deg_);
  x_shift_ = blue * (kBlueHourX - zenith_xy.x());
  y_shift_ = blue * (kBlueHourY - zenith_xy.y());
  IntegrateLight(cells, scale);
}

void Sky::SetSun() {
  // Spectral attenuation through the air mass of the refracted centre, faded over the disc.
  const double apparent_deg = sun_elevation_deg_ + RefractionDeg(sun_elevation_deg_);
  const double visible = VisibleDiscFraction(sun_elevation_deg_);
  if (visible > 0.0) {
    const Eigen::Vector3d rgb = XyzToRgb(SunDirectNormalXyz(
        KastenYoungAirMass(apparent_deg), OzoneAirMass(apparent_deg), config_.turbidity));
    const double disc_solid_angle = 2.0 * kPi * (1.0 - std::cos(kSunAngularRadiusRad));
    sun_disc_radiance_ = ToFloat(rgb / disc_solid_angle);
    sun_illuminance_ = ToFloat(rgb * visible);
  }
}

Eigen::Vector2d Sky::SetDistribution() {
  // The sun's own position by day, held on the horizon (same azimuth) once it has set.
  const double t = config_.turbidity;
  distribution_sun_ = to_sun_;
  if (distribution_sun_.z() < 0.0) {
    const Eigen::Vector2d horizontal = to_sun_.head<2>();
    distribution_sun_ = horizontal.norm() > 1e-9
                            ? Eigen::Vector3d(horizontal.x(), horizontal.y(), 0.0).normalized()
                            : Eigen::Vector3d::UnitX();
  }
  const double sun_zenith = std::acos(std::clamp(distribution_sun_.z(), 0.0, 1.0));
  perez_Y_ = LuminanceCoefficients(t);
  perez_x_ = XCoefficients(t);
  perez_y_ = YCoefficients(t);
  const double zenith_x = ZenithChromaticity(kZenithX, t, sun_zenith);
  const double zenith_y = ZenithChromaticity(kZenithY, t, sun_zenith);
  Y_over_zenith_perez_ = ZenithLuminance(t, sun_zenith) / PerezF(perez_Y_, 1.0, sun_zenith);
  x_over_zenith_perez_ = zenith_x / PerezF(perez_x_, 1.0, sun_zenith);
  y_over_zenith_perez_ = zenith_y / PerezF(perez_y_, 1.0, sun_zenith);
  return {zenith_x, zenith_y};
}

std::vector<Sky::SkyCell> Sky::EvaluateGrid(double& preetham_horizontal_lx) const {
  std::vector<SkyCell> cells(kGridBands * kGridAzimuths);
  preetham_horizontal_lx = 0.0;
  for (int band = 0; band < kGridBands; ++band) {
    const double z = (band + 0.5) / kGridBands;
    const double r = std::sqrt(1.0 - z * z);
    for (int step = 0; step < kGridAzimuths; ++step) {
      const double phi = 2.0 * kPi * (step + 0.5) / kGridAzimuths;
      SkyCell& cell = cells[band * kGridAzimuths + step];
      cell.direction = {r * std::cos(phi), r * std::sin(phi), z};
      const double gamma = std::acos(std::clamp(cell.direction.dot(distribution_sun_), -1.0, 1.0));
      cell.luminance = Y_over_zenith_perez_ * PerezF(perez_Y_, z, gamma);
      cell.x = x_over_zenith_perez_ * PerezF(perez_x_, z, gamma);
      cell.y = y_over_zenith_perez_ * PerezF(perez_y_, z, gamma);
      preetham_horizontal_lx += cell.luminance * z * kCellSolidAngle;
    }
  }
  return cells;
}

double Sky::TwilightScale(double preetham_horizontal_lx) const {
  // Low sun and twilight: the sky's horizontal illuminance follows the reference curve less the
  // direct sun (log-blended into Preetham's own from 0 to 20 deg).
  if (sun_elevation_deg_ >= kPreethamFromElevationDeg) return 1.0;
  const double sun_direct_horizontal_lx =
      0.2126 * sun_illuminance_.x() + 0.7152 * sun_illuminance_.y() + 0.0722 * sun_illuminance_.z();
  const double reference_lx = ReferenceGlobalIlluminanceLx(sun_elevation_deg_);
  const double reference_sky_lx =
      std::max(reference_lx - sun_direct_horizontal_lx * std::max(0.0, to_sun_.z()),
               kMinSkyShareOfReference * reference_lx);
  const double w = SmoothStep(0.0, kPreethamFromElevationDeg, sun_elevation_deg_);
  const double target_lx =
      std::exp((1.0 - w) * std::log(reference_sky_lx) + w * std::log(preetham_horizontal_lx));
  return target_lx / preetham_horizontal_lx;
}

void Sky::IntegrateLight(const std::vector<SkyCell>& cells, double scale) {
  // The final sky radiance on the grid: horizontal illuminance and the SH projection of the upper
  // hemisphere.
  Eigen::Vector3d horizontal = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 9> sh;
  sh.fill(Eigen::Vector3d::Zero());
  for (const SkyCell& cell : cells) {
    const Eigen::Vector3d radiance =
        XyYToRgb(cell.x + x_shift_, cell.y + y_shift_, cell.luminance * scale) +
        NightRadiance(cell.direction.z());
    horizontal += radiance * (cell.direction.z() * kCellSolidAngle);
    const std::array<double, 9> basis = ShBasis(cell.direction);
    for (int i = 0; i < 9; ++i) sh[i] += radiance * (basis[i] * kCellSolidAngle);
  }
  horizontal_sky_illuminance_ = ToFloat(horizontal);

  // Ground: Lambertian, lit by the sky and the sun on a horizontal surface; uniform over the
  // lower hemisphere, whose SH projection is analytic (only l = 0 and Y_1,0 are non-zero).
  const Eigen::Vector3d ground =
      config_.ground_albedo / kPi *
      (horizontal + sun_illuminance_.cast<double>() * std::max(0.0, to_sun_.z()));
  ground_radiance_ = ToFloat(ground);
  sh[0] += ground * (kSh0 * 2.0 * kPi);
  sh[2] += ground * (-kSh1 * kPi);

  // Irradiance: band l times the clamped-cosine factor.
  for (int i = 0; i < 9; ++i) {
    const int band = i == 0 ? 0 : (i < 4 ? 1 : 2);
    irradiance_sh_[i] = ToFloat(sh[i] * kCosineBand[band]);
  }
}

Eigen::Vector3d Sky::NightRadiance(double z) const {
  const double from_zenith = (1.0 - z) * (1.0 - z);
  return XyYToRgb(kNightX, kNightY,
                  config_.night_sky_zenith_luminance_cd_m2 *
                      (1.0 + kNightHorizonBrightening * from_zenith)) +
         XyYToRgb(kUrbanGlowX, kUrbanGlowY,
                  config_.urban_sky_glow_zenith_luminance_cd_m2 *
                      (1.0 + kUrbanGlowHorizonBrightening * from_zenith));
}

Eigen::Vector3d Sky::ScatteredSkyRadiance(const Eigen::Vector3d& direction) const {
  const double z = direction.z();
  const double gamma = std::acos(std::clamp(direction.dot(distribution_sun_), -1.0, 1.0));
  return XyYToRgb(x_over_zenith_perez_ * PerezF(perez_x_, z, gamma) + x_shift_,
                  y_over_zenith_perez_ * PerezF(perez_y_, z, gamma) + y_shift_,
                  Y_over_zenith_perez_ * PerezF(perez_Y_, z, gamma));
}

Eigen::Vector3f Sky::Radiance(const Eigen::Vector3d& direction_world) const {
  const double norm = direction_world.norm();
  VTRB_CHECK(std::isfinite(norm) && norm > 0.0);
  const Eigen::Vector3d direction = direction_world / norm;
  if (direction.z() < 0.0) return ground_radiance_;
  return ToFloat(ScatteredSkyRadiance(direction) + NightRadiance(direction.z()));
}

Eigen::Vector3f Sky::HorizontalGlobalIlluminance() const {
  return horizontal_sky_illuminance_ +
         sun_illuminance_ * static_cast<float>(std::max(0.0, to_sun_.z()));
}

std::vector<float> Sky::BakeLatLong(int width, int height) const {
  Require(width >= 1 && width <= 16384, "BakeLatLong width", "in [1, 16384]");
  Require(height >= 1 && height <= 8192, "BakeLatLong height", "in [1, 8192]");
  std::vector<float> table(static_cast<std::size_t>(width) * height * 3);
  // Texel centres: theta from the zenith by row, phi from +x towards +y by column.
  for (int row = 0; row < height; ++row) {
    const double theta = kPi * (row + 0.5) / height;
    const double sin_theta = std::sin(theta);
    const double cos_theta = std::cos(theta);
    float* out = table.data() + static_cast<std::size_t>(row) * width * 3;
    for (int column = 0; column < width; ++column) {
      const double phi = 2.0 * kPi * (column + 0.5) / width;
      const Eigen::Vector3f radiance =
          Radiance({sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta});
      out[3 * column + 0] = radiance.x();
      out[3 * column + 1] = radiance.y();
      out[3 * column + 2] = radiance.z();
    }
  }
  return table;
}

Eigen::Vector3f EvaluateIrradianceSh(const std::array<Eigen::Vector3f, 9>& sh,
                                     const Eigen::Vector3d& normal) {
  const std::array<double, 9> basis = ShBasis(normal.normalized());
  Eigen::Vector3d irradiance = Eigen::Vector3d::Zero();
  for (int i = 0; i < 9; ++i) irradiance += sh[i].cast<double>() * basis[i];
  return ToFloat(irradiance);
}

}  // namespace vtrb::sim
