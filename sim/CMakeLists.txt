# sim: MuJoCo world, headless EGL rendering, lighting. The only module that links MuJoCo and EGL.
add_library(vtrb_sim
  camera_effects.cc
  daylight.cc
  egl_context.cc
  hdr_renderer.cc
  hdr_scene.cc
  relief_horizon.cc
  radiometric_camera.cc
  scene_lighting.cc
  sky.cc
  stereo_camera.cc
  stereo_renderer.cc
  sun.cc
  world.cc
)
add_library(vtrbench::sim ALIAS vtrb_sim)
target_link_libraries(vtrb_sim
  PUBLIC vtrbench::robot vtrbench::scenes
  PRIVATE vtrbench::options mujoco::mujoco OpenGL::EGL OpenGL::OpenGL)
# The camera effects' per-pixel loops: let the compiler vectorise them (sqrt without errno).
set_source_files_properties(camera_effects.cc radiometric_camera.cc
  PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
