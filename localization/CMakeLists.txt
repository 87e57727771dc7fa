# localization: stereo, features, matching, pose estimation, VO, map, localization. Depends on robot
# only (it must run on real camera images too); it never links sim.
add_library(vtrb_localization
  features/extractor_factory.cc
  map/pose_graph.cc
  matching/descriptor_matcher.cc
  navigator/localizer.cc
  navigator/navigator.cc
  pose/point_alignment.cc
  stereo/stereo_features.cc
  stereo/stereo_matcher.cc
  vo/visual_odometry.cc
)
add_library(vtrbench::localization ALIAS vtrb_localization)
target_link_libraries(vtrb_localization
  PUBLIC vtrbench::robot opencv_core
  PRIVATE vtrbench::options opencv_imgproc opencv_calib3d opencv_features2d)
