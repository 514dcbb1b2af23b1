# reference: the double-precision CPU renderer, its Phong model and sampler, frame
# error metrics and the accuracy views. For tests and benchmarks, not the server.
add_library(reference
  accuracy_views.cpp
  frame_error.cpp
  phong_model.cpp
  reference_renderer.cpp
  texture_sampler.cpp)
target_include_directories(reference PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(reference PUBLIC model)
