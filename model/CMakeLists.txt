# model: CPU scene data, no GL and no image codecs: Image, the paper's mesh format,
# the glTF and OBJ models and their loaders, textures and their mip chains, the camera and its
# collision with a model's surface, FrameSpec.
glserve_embed("${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_assets.h" glserve::assets
  assets/house.json)

add_library(model
  bounding_sphere.cpp
  camera.cpp
  closed_surface.cpp
  clusters.cpp
  draw_order.cpp
  feature_edges.cpp
  frame_spec.cpp
  gltf_header.cpp
  gltf_meshopt.cpp
  merge_primitives.cpp
  gltf_loader.cpp
  lod.cpp
  paper_mesh.cpp
  mip_chain.cpp
  model.cpp
  model_codec.cpp
  model_files.cpp
  normal_map.cpp
  obj_loader.cpp
  ply_loader.cpp
  stl_loader.cpp
  tds_loader.cpp
  surface_bvh.cpp
  texture_gen.cpp
  tinygltf_impl.cpp
  view_collision.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_assets.h")
target_include_directories(model
  PUBLIC "${PROJECT_SOURCE_DIR}"
  PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(model
  PUBLIC glm::glm
  PRIVATE nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer Threads::Threads)

# tinygltf from Debian's header only: its .so decodes images with stb_image and
# reads files itself; compiled here without either (model/tinygltf_impl.cpp).
pkg_check_modules(TINYGLTF REQUIRED tinygltf>=2.7)
target_include_directories(model SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIRS})
target_compile_definitions(model PRIVATE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_FS)
