// What the camera adds to the rendered light: sun flare, auto-exposure, sensor noise, clipping.

#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "robot/pose.h"
#include "robot/stereo_frame.h"
#include "robot/stereo_rig.h"
#include "sim/stereo_renderer.h"
#include "sim/world.h"

namespace vtrb::sim {

/// The sun as one eye sees it.
struct SunInImage {
  bool visible = false;     ///< above the horizon, in front of the camera and not occluded
  double u = 0.0;           ///< projected column, pixels (may lie outside the image)
  double v = 0.0;           ///< projected row, pixels
  double off_axis_deg = 0;  ///< angle between the optical axis and the direction to the sun
  /// Brightness of the sun's disc relative to the daytime sun (0..1, from Lighting::sun_diffuse).
  double intensity = 0.0;
};

/// Where the sun is in the image of a camera at `T_world_camera` (vision frame: x right, y down,
/// z forward), and whether the world hides it: a ray from the camera towards the sun is cast
/// through the world's geoms with mj_ray (World::RayBlocked).
SunInImage LocateSun(const World& world, const Pose3& T_world_camera, const robot::StereoRig& rig,
                     const Lighting& lighting);
/// Both eyes of the rig at the world's current state.
std::array<SunInImage, 2> LocateSunInEyes(const World& world, const Lighting& lighting);

/// Post-processing of a rendered stereo pair into what the XB3-like camera would deliver. Works on
/// the light the renderer gives (8-bit), taken as scene radiance at unit gain:
///
///  1. to light: value^gamma (gamma 1 by default: fixed-function OpenGL sums light linearly in
///     the values it writes);
///  2. sun flare, when the sun is visible and within `flare.max_off_axis_deg` of the optical axis:
///     veiling glare (uniform), a bloom around the projected sun (a saturating core and a wide
///     halo), and ghosts along the line from the sun through the image centre; all scale with the
///     sun's intensity and fade as 1 - smoothstep(0, max_off_axis, angle);
///  3. auto-exposure: the gain follows target / (mean brightness of the lower two thirds of both
///     eyes, the ground, each sample clipped at full scale), clamped to
///     [min_gain, max_gain], with a first-order lag of `time_constant_s` in simulated time (the
///     first frame after construction or Reset() jumps to the target); both eyes share the gain;
///  4. sensor noise after the gain: shot noise (Poisson, Gaussian approximation) with `full_well_e`
///     electrons at full scale and unit gain, plus read noise `read_noise_e` electrons before the
///     gain and `adc_noise_dn` after it; so the noise grows with the gain. One seeded
///     std::mt19937_64 per eye; the noise never changes the exposure;
///  5. clipping at full scale (saturation) and value^(1/gamma) back to 8 bits.
///
/// Same config and seed and the same frames in the same order give identical bytes.
class CameraEffects {
 public:
  struct Flare {
    bool enabled = true;
    double max_off_axis_deg = 60.0;  ///< no flare beyond this angle from the optical axis
    double veil = 0.08;              ///< veiling glare added everywhere (linear, at full flare)
    double core = 8.0;               ///< peak of the bloom's core (linear; > 1 saturates)
    double core_radius_px = 20.0;
    double halo = 0.9;  ///< halo strength at halo_radius_px from the sun
    double halo_radius_px = 70.0;
    double ghosts = 0.12;  ///< brightness of the ghosts
  };
  struct Exposure {
    bool enabled = true;
    double target = 0.42;          ///< mean brightness (0..1) the gain aims for
    double min_gain = 0.5;         ///< bright scenes: at most this much darker than rendered
    double max_gain = 16.0;        ///< dark scenes: at most this much brighter
    double time_constant_s = 0.5;  ///< first-order lag, simulated seconds
  };
  struct Noise {
    bool enabled = true;
    std::uint64_t seed = 1;
    double full_well_e = 6000.0;  ///< electrons at full scale at unit gain
    double read_noise_e = 8.0;    ///< before the gain, electrons (rms)
    double adc_noise_dn = 0.6;    ///< after the gain, 8-bit linear counts (rms)
  };
  struct Config {
    double gamma = 1.0;  ///< encoding of the rendered and the output values, in [1, 3]
    Flare flare;
    Exposure exposure;
    Noise noise;

    /// Throws vtrb::InputError naming the field and its allowed range.
    void Validate() const;
  };

  /// Throws vtrb::InputError on a bad config.
  explicit CameraEffects(const Config& config);

  const Config& config() const { return config_; }

  /// Applies the effects to both eyes of `frame` in place (frame.t_ns drives the exposure lag).
  /// `sun` holds the sun in the left and right eye (LocateSunInEyes); pass {} for no sun.
  void Apply(const std::array<SunInImage, 2>& sun, robot::StereoFrame& frame);

  /// Forgets the exposure history (the next frame's gain jumps to its target) and restarts the
  /// noise streams from the seed.
  void Reset();

  /// Gain used for the last frame (1 before the first).
  double gain() const { return gain_; }

 private:
  void AddFlare(const SunInImage& sun, int width, int height, std::vector<float>& linear);
  void Finish(std::vector<float>& linear, std::mt19937_64& rng, robot::RgbImage& image);

  Config config_;
  std::array<float, 256> to_linear_{};
  std::vector<std::uint8_t> to_byte_;  ///< light [0, 1] in 65536 steps -> 8-bit
  std::vector<float> normal_table_;    ///< standard normal quantiles, 4096 equiprobable cells
  std::array<std::vector<float>, 2> linear_;
  std::vector<float> normals_;      ///< standard normal draws of the current eye
  std::vector<float> flare_field_;  ///< flare light per pixel of the last sun
  std::array<double, 3> flare_key_{};
  bool flare_field_valid_ = false;
  std::mt19937_64 rng_left_;
  std::mt19937_64 rng_right_;
  double gain_ = 1.0;
  std::optional<std::int64_t> last_t_ns_;
};

}  // namespace vtrb::sim
