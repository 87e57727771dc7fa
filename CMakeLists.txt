cmake_minimum_required(VERSION 3.25)
project(vtrbench VERSION 0.1.0 LANGUAGES CXX)

option(VTRB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VTRB_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(VTRB_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(VTRB_FUZZ "Build with libFuzzer instrumentation (clang) and the loaders' fuzz targets" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
find_package(mujoco REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Torch REQUIRED)

# Options every vtrbench target builds with: C++20, warnings on, optional sanitizers.
add_library(vtrb_options INTERFACE)
add_library(vtrbench::options ALIAS vtrb_options)
target_compile_features(vtrb_options INTERFACE cxx_std_20)
target_compile_options(vtrb_options INTERFACE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
target_include_directories(vtrb_options INTERFACE ${PROJECT_SOURCE_DIR})
if(VTRB_SANITIZE)
  target_compile_options(vtrb_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(vtrb_options INTERFACE -fsanitize=address,undefined)
endif()
if(VTRB_FUZZ)
  target_compile_options(vtrb_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-omit-frame-pointer)
  target_link_options(vtrb_options INTERFACE -fsanitize=address,undefined)
endif()

# Modules, in dependency order: each links only the ones listed before it.
add_subdirectory(robot)
add_subdirectory(config)
add_subdirectory(scenes)
add_subdirectory(sim)
add_subdirectory(localization)
add_subdirectory(controller)
add_subdirectory(scenarios)

# The architecture's rule the build checks: localization must run on real camera images and the
# controller on the vehicle, so neither links the simulator.
foreach(module vtrb_localization vtrb_controller)
  get_target_property(module_links ${module} LINK_LIBRARIES)
  foreach(forbidden vtrbench::sim vtrb_sim vtrbench::scenes mujoco::mujoco)
    if(forbidden IN_LIST module_links)
      message(FATAL_ERROR "${module} must not link ${forbidden}")
    endif()
  endforeach()
endforeach()

if(VTRB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
