#include "controller/tracker_factory.h"

#include "robot/util/input_error.h"

namespace vtrb::controller {
namespace {

[[noreturn]] void ThrowUnknownType(std::string_view type) {
  throw InputError("tracker: field 'type' is '" + std::string(type) +
                   "', must be one of: geometric, mpc");
}

}  // namespace

void TrackerConfig::Validate() const {
  if (type == "geometric") return geometric.Validate();
  if (type == "mpc") return mpc.Validate();
  ThrowUnknownType(type);
}

std::unique_ptr<PathTracker> MakeTracker(const TrackerConfig& config) {
  return MakeTracker(config.type, config);
}

std::unique_ptr<PathTracker> MakeTracker(std::string_view type, const TrackerConfig& config) {
  if (type == "geometric") return std::make_unique<GeometricTracker>(config.geometric);
  if (type == "mpc") return std::make_unique<MpcTracker>(config.mpc);
  ThrowUnknownType(type);
}

}  // namespace vtrb::controller
