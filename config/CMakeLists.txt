# config: the project's config library. The strict YAML reader (file:line:col and the field in
# every error) and the archives that read, write and validate a component's Config through its
# Serialize visitor. Depends on yaml-cpp and util only.
add_library(vtrb_config
  yaml_archive.cc
  yaml_reader.cc
)
add_library(vtrbench::config ALIAS vtrb_config)
target_link_libraries(vtrb_config
  PUBLIC vtrbench::util yaml-cpp
  PRIVATE vtrbench::options)
target_include_directories(vtrb_config PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(vtrb_config PUBLIC cxx_std_20)
