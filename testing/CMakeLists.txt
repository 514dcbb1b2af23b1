# testing: what only tests and benchmarks use (generated shapes, frame differences);
# glserve never links it.
add_library(testing
  image_diff.cpp
  shape_gen.cpp)
target_include_directories(testing PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(testing PUBLIC model)
