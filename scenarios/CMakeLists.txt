# scenarios: jobs that wire the modules together, and the single CLI `vtrbench`.
add_library(vtrb_scenarios
  bench.cc
  capture.cc
  compare.cc
  dataset.cc
  diff.cc
  expectations.cc
  image_io.cc
  pose_error.cc
  render_job.cc
  report_job.cc
  runner.cc
  scenario.cc
  sweep.cc
  teach_driver.cc
  teach_folder.cc
  train_job.cc
  world_job.cc
  yaml_fields.cc
)
add_library(vtrbench::scenarios ALIAS vtrb_scenarios)
target_compile_definitions(vtrb_scenarios PUBLIC VTRB_VERSION="${PROJECT_VERSION}")
# The report script travels inside the binary (`vtrbench report` writes it to a temporary file and
# runs it with Debian's python3 + matplotlib), so an installed vtrbench needs no source tree.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/report.py VTRB_REPORT_PY)
configure_file(report_script.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/scenarios/report_script.h
  @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS report.py)
target_include_directories(vtrb_scenarios PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(vtrb_scenarios
  PUBLIC vtrbench::robot vtrbench::scenes vtrbench::sim vtrbench::localization nlohmann_json::nlohmann_json
  PRIVATE vtrbench::controller vtrbench::options opencv_core opencv_imgproc opencv_imgcodecs)

add_executable(vtrbench main.cc)
target_link_libraries(vtrbench PRIVATE vtrbench::scenarios vtrbench::options CLI11::CLI11
  nlohmann_json::nlohmann_json)
