#include "controller/tracker_factory.h"

#include "robot/util/input_error.h"
#include "robot/util/name_value.h"

namespace vtrb::controller {
namespace {

[[noreturn]] void ThrowUnknownType(std::string_view type) {
  throw InputError("tracker: field 'type' is '" + std::string(type) +
                   "', must be one of: geometric, mpc");
}

/// The trackers' configs with the speed written in.
GeometricTracker::Config GeometricOf(const TrackerConfig& config) {
  GeometricTracker::Config geometric = config.geometric;
  geometric.speed_mps = config.max_speed_mps;
  return geometric;
}

MpcTracker::Config MpcOf(const TrackerConfig& config) {
  MpcTracker::Config mpc = config.mpc;
  mpc.speed.max_speed_mps = config.max_speed_mps;
  return mpc;
}

}  // namespace

void TrackerConfig::Validate() const {
  CheckField(type == "geometric" || type == "mpc", "type", "mpc or geometric");
  CheckField(max_speed_mps > 0.05 && max_speed_mps <= 3, "max_speed_mps", "in (0.05, 3] m/s");
  if (type == "geometric") GeometricOf(*this).Validate();
  if (type == "mpc") MpcOf(*this).Validate();
}

std::unique_ptr<PathTracker> MakeTracker(const TrackerConfig& config) {
  return MakeTracker(config.type, config);
}

std::unique_ptr<PathTracker> MakeTracker(std::string_view type, const TrackerConfig& config) {
  if (type == "geometric") return std::make_unique<GeometricTracker>(GeometricOf(config));
  if (type == "mpc") return std::make_unique<MpcTracker>(MpcOf(config));
  ThrowUnknownType(type);
}

}  // namespace vtrb::controller
