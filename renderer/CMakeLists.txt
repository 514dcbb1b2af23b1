# renderer: GL only: the EGL context, GL object owners, render targets, shading
# programs, the uploaded scene, Renderer.
# scripts/shader-mutants.sh points this at a mutated copy in its own build
# folder; everyone else embeds shaders/ itself.
set(GLSERVE_SHADER_DIR "${PROJECT_SOURCE_DIR}/shaders" CACHE PATH "Folder the embedded shaders are read from")
set(GLSERVE_SHADER_FILES
  "${GLSERVE_SHADER_DIR}/lighting.glsl" "${GLSERVE_SHADER_DIR}/phong.vert" "${GLSERVE_SHADER_DIR}/phong.frag"
  "${GLSERVE_SHADER_DIR}/gouraud.vert" "${GLSERVE_SHADER_DIR}/gouraud.frag"
  "${GLSERVE_SHADER_DIR}/fullscreen.vert" "${GLSERVE_SHADER_DIR}/msaa_resolve.frag"
  "${GLSERVE_SHADER_DIR}/fxaa.frag"
  "${GLSERVE_SHADER_DIR}/edge_aa.vert" "${GLSERVE_SHADER_DIR}/edge_aa.frag")
# The server's render version (cmake/RenderVersion.cmake) hashes the shaders that are embedded.
set(GLSERVE_SHADER_FILES "${GLSERVE_SHADER_FILES}" PARENT_SCOPE)
glserve_embed("${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_shaders.h" glserve::shaders ${GLSERVE_SHADER_FILES})

add_library(renderer
  builtin_textures.cpp
  edge_pass.cpp
  gl_context.cpp
  gl_objects.cpp
  gpu_model.cpp
  heap_tuning.cpp
  offscreen_target.cpp
  post_program.cpp
  renderer.cpp
  shading_program.cpp
  target_cache.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_shaders.h")
target_include_directories(renderer
  PUBLIC "${PROJECT_SOURCE_DIR}"
  PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(renderer
  PUBLIC model PkgConfig::EGL PkgConfig::GLESV2)
