# model: CPU scene data, no GL and no image codecs: Image, the mesh and its loader,
# textures and their mip chains, the camera, FrameSpec.
glserve_embed("${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_assets.h" glserve::assets
  assets/house.json)

add_library(model
  camera.cpp
  frame_spec.cpp
  mesh.cpp
  mip_chain.cpp
  texture_gen.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_assets.h")
target_include_directories(model
  PUBLIC "${PROJECT_SOURCE_DIR}"
  PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(model
  PUBLIC glm::glm
  PRIVATE nlohmann_json::nlohmann_json)
