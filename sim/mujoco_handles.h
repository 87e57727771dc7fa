#pragma once
// RAII owners of MuJoCo's C handles. Included only by sim's sources (it pulls in mujoco.h).

#include <mujoco/mujoco.h>

#include <memory>

namespace vtrb::sim {

struct ModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct DataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};

/// Owns an mjModel.
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
/// Owns an mjData.
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

}  // namespace vtrb::sim
