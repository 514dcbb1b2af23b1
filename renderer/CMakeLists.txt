# renderer: EGL context, GL objects, mesh, textures, camera, frame rendering, PNG.
glserve_embed("${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_shaders.h" glserve::shaders
  shaders/lighting.glsl shaders/phong.vert shaders/phong.frag shaders/gouraud.vert shaders/gouraud.frag)
glserve_embed("${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_assets.h" glserve::assets
  assets/house.json)

add_library(renderer
  accuracy_views.cpp
  camera.cpp
  frame_error.cpp
  frame_spec.cpp
  gl_context.cpp
  gl_objects.cpp
  gpu_scene.cpp
  mesh.cpp
  mip_chain.cpp
  offscreen_target.cpp
  phong_model.cpp
  png_codec.cpp
  png_deflate.cpp
  reference_renderer.cpp
  renderer.cpp
  shading_program.cpp
  texture_gen.cpp
  texture_sampler.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_shaders.h"
  "${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_assets.h")
target_include_directories(renderer
  PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}"
  PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(renderer
  PUBLIC glm::glm PkgConfig::EGL PkgConfig::GLESV2
  PRIVATE PkgConfig::LIBPNG PkgConfig::LIBDEFLATE nlohmann_json::nlohmann_json)
