# controller: path trackers on the estimated pose relative to the taught path. Depends on robot only.
add_library(vtrb_controller
  path_tracker.cc
)
add_library(vtrbench::controller ALIAS vtrb_controller)
target_link_libraries(vtrb_controller
  PUBLIC vtrbench::robot
  PRIVATE vtrbench::options)
