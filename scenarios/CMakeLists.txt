# scenarios: jobs that wire the modules together, and the single CLI `vtrbench`.
add_library(vtrb_scenarios
  bench.cc
  capture.cc
  compare.cc
  dataset.cc
  image_io.cc
  render_job.cc
  runner.cc
  scenario.cc
  teach_driver.cc
  train_job.cc
  world_job.cc
  yaml_fields.cc
)
add_library(vtrbench::scenarios ALIAS vtrb_scenarios)
target_link_libraries(vtrb_scenarios
  PUBLIC vtrbench::robot vtrbench::scenes vtrbench::sim vtrbench::localization nlohmann_json::nlohmann_json
  PRIVATE vtrbench::controller vtrbench::options opencv_core opencv_imgproc opencv_imgcodecs)

add_executable(vtrbench main.cc)
target_link_libraries(vtrbench PRIVATE vtrbench::scenarios vtrbench::options CLI11::CLI11
  nlohmann_json::nlohmann_json)
