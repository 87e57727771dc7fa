#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "controller/mpc_tracker.h"
#include "controller/path_tracker.h"
#include "controller/tracker.h"

namespace vtrb::controller {

/// Which tracker to make and the configs of all of them (only the chosen one is used), as a
/// scenario's `controller:` section would hold them.
struct TrackerConfig {
  std::string type = "mpc";  ///< "geometric" | "mpc"
  GeometricTracker::Config geometric;
  MpcTracker::Config mpc;

  bool operator==(const TrackerConfig&) const = default;

  /// Throws vtrb::InputError naming the field when the type is unknown or a value of the chosen
  /// tracker's config is out of range.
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
