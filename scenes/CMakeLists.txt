# scenes: world descriptions and the world generator. Writes MJCF fragments and texture files; needs no
# MuJoCo runtime.
add_library(vtrb_scenes
  drivability.cc
  route.cc
  terrain.cc
  textures.cc
  world.cc
  world_description.cc
)
add_library(vtrbench::scenes ALIAS vtrb_scenes)
target_link_libraries(vtrb_scenes
  PUBLIC vtrbench::robot vtrbench::config
  PRIVATE vtrbench::options opencv_core opencv_imgproc opencv_imgcodecs)
target_compile_definitions(vtrb_scenes PRIVATE
  VTRB_SHIPPED_WORLDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/worlds")
