# util: generic utilities of every module (atomic files, hashing, errors and checks, angles,
# medians, MJCF number text, the allocator's tuning). Depends on the standard library only.
add_subdirectory(util)

# robot: the robot's hardware interface. Depends on Eigen and util only.
add_library(vtrb_robot
  grizzly.cc
  gyro.cc
  stereo_rig.cc
  wheel_odometry.cc
)
add_library(vtrbench::robot ALIAS vtrb_robot)
target_link_libraries(vtrb_robot
  PUBLIC Eigen3::Eigen vtrbench::util
  PRIVATE vtrbench::options)
target_include_directories(vtrb_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(vtrb_robot PUBLIC cxx_std_20)
