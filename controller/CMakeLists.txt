# controller: path trackers on the estimated pose relative to the taught path. Depends on robot only.
add_library(vtrb_controller
  local_path.cc
  mpc_tracker.cc
  path_tracker.cc
  qp_solver.cc
  speed_profile.cc
  tracker_factory.cc
)
add_library(vtrbench::controller ALIAS vtrb_controller)
target_link_libraries(vtrb_controller
  PUBLIC vtrbench::robot
  PRIVATE vtrbench::options)
