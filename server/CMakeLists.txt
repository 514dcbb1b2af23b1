# server: HTTP routes, request schema, render pool, metrics, CLI; `glserve` is a thin main over it.
glserve_embed("${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_web.h" glserve::web
  web/index.html web/app.js web/style.css)
glserve_embed("${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_docs.h" glserve::docs docs/openapi.yaml)

# Every source of the rooms that decide a frame's bytes, by a glob on purpose:
# a file left out of a hand-kept list would let its change keep an old ETag.
# CONFIGURE_DEPENDS: a file added later is found at the next build.
file(GLOB_RECURSE frame_sources CONFIGURE_DEPENDS
  "${PROJECT_SOURCE_DIR}/model/*.cpp" "${PROJECT_SOURCE_DIR}/model/*.h"
  "${PROJECT_SOURCE_DIR}/renderer/*.cpp" "${PROJECT_SOURCE_DIR}/renderer/*.h"
  "${PROJECT_SOURCE_DIR}/codec/*.cpp" "${PROJECT_SOURCE_DIR}/codec/*.h")
list(SORT frame_sources)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
glserve_render_version("${CMAKE_CURRENT_BINARY_DIR}/generated/render_version.h"
  # What else decides the bytes: the compiler and its flags, and the libraries
  # that encode or simplify (Mesa's version is in the ETag at run time, GL_VERSION).
  BUILD "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}} libpng ${LIBPNG_VERSION} libdeflate ${LIBDEFLATE_VERSION} turbojpeg ${TURBOJPEG_VERSION} meshoptimizer ${meshoptimizer_VERSION}"
  FILES ${frame_sources} ${GLSERVE_SHADER_FILES} "${PROJECT_SOURCE_DIR}/assets/house.json"
  # The request's road to a FrameSpec and its encoding.
  "${CMAKE_CURRENT_SOURCE_DIR}/render_request.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/render_request.h"
  "${CMAKE_CURRENT_SOURCE_DIR}/api_json.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/api_json.h"
  "${CMAKE_CURRENT_SOURCE_DIR}/frame_encoding.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/frame_encoding.h"
  "${CMAKE_CURRENT_SOURCE_DIR}/scene_setup.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/scene_setup.h")

add_library(server
  access_control.cpp
  api_json.cpp
  bake_child.cpp
  bake_command.cpp
  cli.cpp
  connection_loop.cpp
  encode_gate.cpp
  frame_encoding.cpp
  frame_etag.cpp
  http_service.cpp
  httplib_bridge.cpp
  log.cpp
  metrics.cpp
  model_catalog.cpp
  model_registry.cpp
  model_upload.cpp
  multipart_body.cpp
  openapi_document.cpp
  render_command.cpp
  render_pool.cpp
  render_request.cpp
  request_body.cpp
  request_head.cpp
  scene_setup.cpp
  serve_command.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_web.h"
  "${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_docs.h"
  "${CMAKE_CURRENT_BINARY_DIR}/generated/render_version.h")
target_include_directories(server
  PUBLIC "${PROJECT_SOURCE_DIR}"
  PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(server
  PUBLIC renderer codec store model nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE PkgConfig::HTTPLIB PkgConfig::YAMLCPP)

add_executable(glserve main.cpp)
target_link_libraries(glserve PRIVATE server)
# The binary sits at build/<preset>/glserve; README and scripts call it there.
set_target_properties(glserve PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
