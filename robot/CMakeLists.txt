# robot: the robot's hardware interface. Depends on Eigen only.
add_library(vtrb_robot
  allocator.cc
  atomic_file.cc
  grizzly.cc
  gyro.cc
  stereo_rig.cc
  wheel_odometry.cc
)
add_library(vtrbench::robot ALIAS vtrb_robot)
target_link_libraries(vtrb_robot
  PUBLIC Eigen3::Eigen
  PRIVATE vtrbench::options)
target_include_directories(vtrb_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(vtrb_robot PUBLIC cxx_std_20)
