#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "controller/mpc_tracker.h"
#include "controller/path_tracker.h"
#include "controller/tracker.h"
#include "robot/util/name_value.h"

namespace vtrb::controller {

/// Which tracker to make and the configs of all of them (only the chosen one is used), as a
/// scenario's `controller:` section holds them: one flat mapping of the fields a scenario sets.
struct TrackerConfig {
  std::string type = "mpc";  ///< "geometric" | "mpc"
  /// The geometric tracker's cruise speed and the MPC's speed cap; MakeTracker writes it into the
  /// chosen tracker's config over geometric.speed_mps and mpc.speed.max_speed_mps.
  double max_speed_mps = 0.8;
  GeometricTracker::Config geometric;
  MpcTracker::Config mpc;

  bool operator==(const TrackerConfig&) const = default;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(type));
    a->Visit(VTRB_NVP(max_speed_mps));
    a->Visit(MakeNameValue("lateral_gain", &geometric.lateral_gain));
    a->Visit(MakeNameValue("heading_gain", &geometric.heading_gain));
    a->Visit(MakeNameValue("max_yaw_rate_radps", &geometric.max_yaw_rate_radps));
    a->Visit(MakeNameValue("lateral_weight", &mpc.lateral_weight));
    a->Visit(MakeNameValue("heading_weight", &mpc.heading_weight));
    a->Visit(MakeNameValue("horizon_steps", &mpc.horizon_steps));
    a->Visit(MakeNameValue("step_s", &mpc.step_s));
    a->Visit(MakeNameValue("max_angular_radps", &mpc.max_angular_radps));
    a->Visit(MakeNameValue("max_linear_accel_mps2", &mpc.max_linear_accel_mps2));
    a->Visit(MakeNameValue("max_angular_accel_radps2", &mpc.max_angular_accel_radps2));
  }

  /// Throws vtrb::FieldError naming the field when the type is unknown, the speed out of
  /// (0.05, 3] m/s or a value of the chosen tracker's config out of range.
  void Validate() const;
};

/// Names MakeTracker accepts.
inline constexpr std::string_view kTrackerTypes[] = {"geometric", "mpc"};

/// The tracker named by config.type, made with its config. Throws vtrb::InputError naming the field
/// ("type", or the tracker's own field) when the name is unknown or a value out of range.
std::unique_ptr<PathTracker> MakeTracker(const TrackerConfig& config);

/// Same, with the name given apart (overrides config.type).
std::unique_ptr<PathTracker> MakeTracker(std::string_view type, const TrackerConfig& config);

}  // namespace vtrb::controller
