# renderer: GL only: the EGL context, GL object owners, render targets, shading
# programs, the uploaded scene, Renderer.
glserve_embed("${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_shaders.h" glserve::shaders
  shaders/lighting.glsl shaders/phong.vert shaders/phong.frag shaders/gouraud.vert shaders/gouraud.frag)

add_library(renderer
  gl_context.cpp
  gl_objects.cpp
  gpu_scene.cpp
  offscreen_target.cpp
  renderer.cpp
  shading_program.cpp
  target_cache.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_shaders.h")
target_include_directories(renderer
  PUBLIC "${PROJECT_SOURCE_DIR}"
  PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(renderer
  PUBLIC model PkgConfig::EGL PkgConfig::GLESV2)
