add_library(vtrb_util
  allocator.cc
  atomic_file.cc
)
add_library(vtrbench::util ALIAS vtrb_util)
target_link_libraries(vtrb_util PRIVATE vtrbench::options)
target_include_directories(vtrb_util PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(vtrb_util PUBLIC cxx_std_20)
