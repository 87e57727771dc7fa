# Loader fuzz targets, one per file format a user hands vtrbench. With VTRB_FUZZ (the `fuzz`
# preset: clang, libFuzzer, ASan + UBSan) each becomes a libFuzzer program NAME_fuzz; in every
# build a replay program NAME_fuzz_replay runs the target's corpus (tests/fuzz/corpus/NAME: the
# shipped files and the inputs fuzzing found worth keeping) as a fast test.
set(VTRB_FUZZ_TARGETS scenario comparison sweep dataset_config train_config world map model
  torch_pickle checkpoint dataset_index teach)
# The targets that run LibTorch (checkpoint: training, on images it writes with OpenCV).
set(torch_targets model torch_pickle checkpoint)
foreach(target ${VTRB_FUZZ_TARGETS})
  set(libs vtrbench::scenarios vtrbench::options)
  if(target IN_LIST torch_targets)
    list(APPEND libs ${TORCH_LIBRARIES})
  endif()
  if(target STREQUAL "checkpoint")
    list(APPEND libs opencv_imgcodecs)
  endif()
  if(VTRB_FUZZ AND target IN_LIST torch_targets)
    # LibTorch's headers as C++17 under clang (localization/CMakeLists.txt).
    set_property(SOURCE ${target}_fuzz.cc APPEND PROPERTY COMPILE_OPTIONS -std=gnu++17)
  endif()
  if(VTRB_FUZZ)
    add_executable(${target}_fuzz ${target}_fuzz.cc)
    target_link_libraries(${target}_fuzz PRIVATE ${libs})
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
  endif()
  add_executable(${target}_fuzz_replay ${target}_fuzz.cc replay_main.cc)
  target_link_libraries(${target}_fuzz_replay PRIVATE ${libs})
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  if(target STREQUAL "model")
    list(APPEND inputs ${PROJECT_SOURCE_DIR}/localization/learned/model/unet_m8.pt)
  endif()
  add_test(NAME fuzz_replay_${target} COMMAND ${target}_fuzz_replay ${inputs})
  if(target STREQUAL "teach" AND (VTRB_SANITIZE OR VTRB_FUZZ))
    # It renders: Mesa's leak that LeakSanitizer cannot attribute (tests/CMakeLists.txt, GL).
    set_tests_properties(fuzz_replay_teach PROPERTIES ENVIRONMENT ASAN_OPTIONS=detect_leaks=0)
  endif()
endforeach()
