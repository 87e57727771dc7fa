# localization: stereo, features, matching, pose estimation, VO, map, localization. Depends on robot
# only (it must run on real camera images too); it never links sim.
add_library(vtrb_localization
  features/extractor_factory.cc
  learned/dataset.cc
  learned/learned_extractor.cc
  learned/losses.cc
  learned/model_file.cc
  learned/network.cc
  learned/reference_weights.cc
  learned/tensor_file.cc
  learned/torch_pickle.cc
  learned/torchscript_export.cc
  learned/torchscript_extractor.cc
  learned/trainer.cc
  map/pose_graph.cc
  matching/descriptor_matcher.cc
  matching/match_refinement.cc
  navigator/localizer.cc
  navigator/navigator.cc
  pose/point_alignment.cc
  stereo/stereo_features.cc
  stereo/stereo_front_end.cc
  stereo/stereo_matcher.cc
  vo/visual_odometry.cc
)
add_library(vtrbench::localization ALIAS vtrb_localization)
target_link_libraries(vtrb_localization
  PUBLIC vtrbench::robot opencv_core
  PRIVATE vtrbench::options opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_features2d
    nlohmann_json::nlohmann_json ${TORCH_LIBRARIES})
# The shipped learned-feature model (trained on the training worlds only; README, Learned features).
set(VTRB_LEARNED_MODEL "${CMAKE_CURRENT_SOURCE_DIR}/learned/model/unet_m8.pt" CACHE FILEPATH
  "Model file loaded by features: learned when no model is named")
set_source_files_properties(learned/learned_extractor.cc PROPERTIES
  COMPILE_DEFINITIONS "VTRB_LEARNED_MODEL_PATH=\"${VTRB_LEARNED_MODEL}\"")
# Clang 14 cannot compile LibTorch 1.13's headers as C++20 (std::vector<c10::IValue> of an
# incomplete type in a constant expression); the fuzz build (clang) compiles the sources that
# include them as C++17, which they are written to.
if(VTRB_FUZZ)
  set_property(SOURCE learned/dataset.cc learned/learned_extractor.cc learned/losses.cc
    learned/model_file.cc learned/network.cc learned/reference_weights.cc learned/tensor_file.cc
    learned/torch_pickle.cc learned/torchscript_export.cc learned/torchscript_extractor.cc
    learned/trainer.cc
    APPEND PROPERTY COMPILE_OPTIONS -std=gnu++17)
endif()
