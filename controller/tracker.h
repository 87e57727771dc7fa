#pragma once

#include "controller/local_path.h"
#include "robot/twist.h"

namespace vtrb::controller {

/// A path tracker: called once per control period (1 / rate_hz()) with the taught path ahead in
/// the current estimated vehicle frame, it returns the twist to hold until the next call. Trackers
/// keep their previous command (acceleration limits apply to the command stream) and stop smoothly
/// at the path's end. Make one with MakeTracker (controller/tracker_factory.h).
class PathTracker {
 public:
  virtual ~PathTracker() = default;

  /// The twist for this control period. An empty path means "no path": decelerate to a stop.
  virtual robot::TwistCommand Update(const LocalPath& path) = 0;

  /// Forgets the command history, as after a stop (the next command starts from standstill).
  virtual void Reset() = 0;

  /// Control rate the tracker's limits assume, Hz.
  virtual double rate_hz() const = 0;
};

}  // namespace vtrb::controller
