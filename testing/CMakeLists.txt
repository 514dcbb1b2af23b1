# testing: what only tests and benchmarks use (generated shapes, frame differences,
# shader variants with a guard removed or a colour tapped);
# glserve never links it.
add_library(testing
  image_diff.cpp
  shader_variants.cpp
  shape_gen.cpp)
target_include_directories(testing PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(testing PUBLIC model renderer)
