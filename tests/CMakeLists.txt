find_package(GTest REQUIRED)
include(GoogleTest)

# Adds one GoogleTest executable: vtrb_add_test(NAME SOURCE LIBS... [LABELS label...] [GL]). Its
# tests are named NAME.Suite.Test, so `ctest -R controller` selects a module.
# GL marks tests that render: under the sanitizers, Mesa's software driver leaves ~112 bytes that
# LeakSanitizer cannot attribute (the driver is unloaded by then), so leak checking is off for
# them; address and undefined-behaviour checks stay on.
# The label threads marks the tests of the parts that run on several threads (LibTorch's CPU
# threads in the extractor and the trainer, the teach folder's lock, the sweep's job runner): the
# tsan preset builds and runs those under ThreadSanitizer.
function(vtrb_add_test name source)
  cmake_parse_arguments(ARG "GL" "" "LIBS;LABELS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} vtrbench::options GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    VTRB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    VTRB_CLI_PATH="$<TARGET_FILE:vtrbench>")
  set(properties "")
  if(ARG_LABELS)
    list(APPEND properties LABELS "${ARG_LABELS}")
  endif()
  if(ARG_GL AND VTRB_SANITIZE)
    list(APPEND properties ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
  if(properties)
    list(PREPEND properties PROPERTIES)
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60 ${properties})
endfunction()

vtrb_add_test(util_angle_test robot/util/angle_test.cc LIBS vtrbench::util)
vtrb_add_test(util_atomic_file_test robot/util/atomic_file_test.cc LIBS vtrbench::util)
vtrb_add_test(util_statistics_test robot/util/statistics_test.cc LIBS vtrbench::util)
vtrb_add_test(robot_stereo_rig_test robot/stereo_rig_test.cc LIBS vtrbench::robot)
vtrb_add_test(robot_grizzly_test robot/grizzly_test.cc LIBS vtrbench::robot)
vtrb_add_test(robot_wheel_odometry_test robot/wheel_odometry_test.cc LIBS vtrbench::robot)
vtrb_add_test(scenes_textures_test scenes/textures_test.cc LIBS vtrbench::scenes)
vtrb_add_test(scenes_world_test scenes/world_test.cc LIBS vtrbench::scenes)
vtrb_add_test(config_yaml_reader_test config/yaml_reader_test.cc LIBS vtrbench::config)
vtrb_add_test(config_yaml_archive_test config/yaml_archive_test.cc LIBS vtrbench::config)
vtrb_add_test(config_component_configs_test config/component_configs_test.cc
  LIBS vtrbench::config vtrbench::localization vtrbench::controller)
vtrb_add_test(sim_sun_test sim/sun_test.cc LIBS vtrbench::sim)
vtrb_add_test(sim_egl_context_test sim/egl_context_test.cc LIBS vtrbench::sim GL)
vtrb_add_test(sim_world_test sim/world_test.cc LIBS vtrbench::sim)
vtrb_add_test(sim_stereo_renderer_test sim/stereo_renderer_test.cc LIBS vtrbench::sim GL)
vtrb_add_test(sim_radiometric_camera_test sim/radiometric_camera_test.cc LIBS vtrbench::sim)
vtrb_add_test(sim_sky_test sim/sky_test.cc LIBS vtrbench::sim)
vtrb_add_test(sim_hdr_renderer_test sim/hdr_renderer_test.cc LIBS vtrbench::sim GL)
vtrb_add_test(sim_hdr_scene_test sim/hdr_scene_test.cc LIBS vtrbench::sim mujoco::mujoco)
vtrb_add_test(sim_relief_horizon_test sim/relief_horizon_test.cc LIBS vtrbench::sim)
vtrb_add_test(scenarios_cli_test scenarios/cli_test.cc LIBS nlohmann_json::nlohmann_json GL)
add_dependencies(scenarios_cli_test vtrbench)
vtrb_add_test(localization_stereo_matcher_test localization/stereo_matcher_test.cc
  LIBS vtrbench::localization opencv_imgproc)
vtrb_add_test(controller_path_tracker_test controller/path_tracker_test.cc LIBS vtrbench::controller)
vtrb_add_test(localization_extractor_factory_test localization/extractor_factory_test.cc
  LIBS vtrbench::localization opencv_imgproc)
vtrb_add_test(localization_learned_network_test localization/learned_network_test.cc
  LIBS vtrbench::localization ${TORCH_LIBRARIES})
vtrb_add_test(localization_learned_losses_test localization/learned_losses_test.cc
  LIBS vtrbench::localization ${TORCH_LIBRARIES})
vtrb_add_test(localization_learned_training_test localization/learned_training_test.cc
  LIBS vtrbench::localization opencv_imgcodecs opencv_imgproc ${TORCH_LIBRARIES} LABELS threads)
add_dependencies(localization_learned_training_test vtrbench)
vtrb_add_test(localization_learned_model_test localization/learned_model_test.cc
  LIBS vtrbench::localization ${TORCH_LIBRARIES} LABELS threads)
vtrb_add_test(localization_reference_parity_test localization/reference_parity_test.cc
  LIBS vtrbench::localization ${TORCH_LIBRARIES})
vtrb_add_test(localization_tensor_file_test localization/tensor_file_test.cc
  LIBS vtrbench::localization ${TORCH_LIBRARIES})
vtrb_add_test(localization_torch_pickle_test localization/torch_pickle_test.cc
  LIBS vtrbench::localization ${TORCH_LIBRARIES})
vtrb_add_test(localization_torchscript_export_test localization/torchscript_export_test.cc
  LIBS vtrbench::localization ${TORCH_LIBRARIES})
vtrb_add_test(localization_torchscript_extractor_test localization/torchscript_extractor_test.cc
  LIBS vtrbench::localization ${TORCH_LIBRARIES} LABELS threads)
vtrb_add_test(localization_stereo_features_test localization/stereo_features_test.cc
  LIBS vtrbench::localization)
vtrb_add_test(localization_stereo_front_end_test localization/stereo_front_end_test.cc
  LIBS vtrbench::localization opencv_imgproc)
vtrb_add_test(localization_descriptor_matcher_test localization/descriptor_matcher_test.cc
  LIBS vtrbench::localization opencv_imgproc)
vtrb_add_test(localization_point_alignment_test localization/point_alignment_test.cc
  LIBS vtrbench::localization)
vtrb_add_test(localization_pose_graph_test localization/pose_graph_test.cc
  LIBS vtrbench::localization)
vtrb_add_test(localization_visual_odometry_test localization/visual_odometry_test.cc
  LIBS vtrbench::localization vtrbench::sim vtrbench::scenes GL)
vtrb_add_test(localization_visual_odometry_slow_test localization/visual_odometry_slow_test.cc
  LIBS vtrbench::localization vtrbench::sim vtrbench::scenes LABELS slow GL)
vtrb_add_test(localization_localizer_test localization/localizer_test.cc
  LIBS vtrbench::localization)
vtrb_add_test(localization_match_refinement_test localization/match_refinement_test.cc
  LIBS vtrbench::localization)
vtrb_add_test(localization_navigator_test localization/navigator_test.cc
  LIBS vtrbench::localization vtrbench::sim vtrbench::scenes GL)
vtrb_add_test(sim_shipped_worlds_test sim/shipped_worlds_test.cc LIBS vtrbench::sim GL)
vtrb_add_test(scenarios_teach_driver_test scenarios/teach_driver_test.cc LIBS vtrbench::scenarios)
vtrb_add_test(scenarios_teach_driver_slow_test scenarios/teach_driver_test.cc
  LIBS vtrbench::scenarios LABELS slow)
target_compile_definitions(scenarios_teach_driver_slow_test PRIVATE VTRB_SLOW_TESTS)
vtrb_add_test(controller_local_path_test controller/local_path_test.cc LIBS vtrbench::controller)
vtrb_add_test(controller_speed_profile_test controller/speed_profile_test.cc LIBS vtrbench::controller)
vtrb_add_test(controller_qp_solver_test controller/qp_solver_test.cc LIBS vtrbench::controller)
vtrb_add_test(controller_mpc_tracker_test controller/mpc_tracker_test.cc LIBS vtrbench::controller)
vtrb_add_test(controller_tracker_factory_test controller/tracker_factory_test.cc
  LIBS vtrbench::controller)
vtrb_add_test(controller_closed_loop_test controller/closed_loop_test.cc LIBS vtrbench::controller)

# Benchmarks (timings, not tests): run by hand, figures go into the README's performance table.
if(VTRB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(localization_learned_benchmark localization/learned_benchmark.cc)
  target_link_libraries(localization_learned_benchmark PRIVATE vtrbench::localization
    vtrbench::options benchmark::benchmark ${TORCH_LIBRARIES})
  add_executable(controller_tracker_benchmark controller/tracker_benchmark.cc)
  target_link_libraries(controller_tracker_benchmark PRIVATE vtrbench::controller vtrbench::options
    benchmark::benchmark)
endif()
vtrb_add_test(sim_camera_effects_test sim/camera_effects_test.cc LIBS vtrbench::sim)
vtrb_add_test(sim_scene_lighting_test sim/scene_lighting_test.cc LIBS vtrbench::sim)
vtrb_add_test(sim_lighting_render_test sim/lighting_render_test.cc LIBS vtrbench::sim GL)
vtrb_add_test(scenarios_scenario_test scenarios/scenario_test.cc LIBS vtrbench::scenarios)
vtrb_add_test(scenarios_teach_folder_test scenarios/teach_folder_test.cc LIBS vtrbench::scenarios
  LABELS threads)
vtrb_add_test(scenarios_pose_error_test scenarios/pose_error_test.cc LIBS vtrbench::scenarios)
vtrb_add_test(scenarios_runner_test scenarios/runner_test.cc LIBS vtrbench::scenarios GL)
vtrb_add_test(scenarios_runner_slow_test scenarios/runner_slow_test.cc LIBS vtrbench::scenarios
  LABELS slow GL)
vtrb_add_test(scenarios_compare_test scenarios/compare_test.cc LIBS vtrbench::scenarios GL)
vtrb_add_test(scenarios_dataset_test scenarios/dataset_test.cc
  LIBS vtrbench::scenarios vtrbench::localization opencv_imgcodecs GL)
add_dependencies(scenarios_dataset_test vtrbench)
vtrb_add_test(scenarios_sweep_test scenarios/sweep_test.cc LIBS vtrbench::scenarios LABELS threads)
vtrb_add_test(scenarios_sweep_cli_test scenarios/sweep_cli_test.cc
  LIBS nlohmann_json::nlohmann_json LABELS threads GL)
add_dependencies(scenarios_sweep_cli_test vtrbench)
vtrb_add_test(scenarios_report_test scenarios/report_test.cc LIBS nlohmann_json::nlohmann_json GL)
add_dependencies(scenarios_report_test vtrbench)
vtrb_add_test(scenarios_slurm_test scenarios/slurm_test.cc LIBS nlohmann_json::nlohmann_json
  LABELS slurm GL)
add_dependencies(scenarios_slurm_test vtrbench)
find_package(tinyxml2 REQUIRED)
vtrb_add_test(scenarios_expectations_test scenarios/expectations_test.cc
  LIBS vtrbench::scenarios tinyxml2::tinyxml2)
vtrb_add_test(scenarios_ci_gate_cli_test scenarios/ci_gate_cli_test.cc
  LIBS nlohmann_json::nlohmann_json yaml-cpp tinyxml2::tinyxml2 GL)
add_dependencies(scenarios_ci_gate_cli_test vtrbench)
# The set-up scripts and the report's plots, checked in sandboxes (no install, no system file).
add_test(NAME tools_scripts_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/scripts_test.sh)
add_test(NAME tools_report_min_inliers_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/report_min_inliers_test.py)
vtrb_add_test(scenarios_run_kill_test scenarios/run_kill_test.cc
  LIBS nlohmann_json::nlohmann_json GL)
add_dependencies(scenarios_run_kill_test vtrbench)
add_subdirectory(fuzz)
# tools/daylight_compare.py (renders against the real camera through a day), on synthetic images.
add_test(NAME tools_daylight_compare_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/daylight_compare_test.py)
