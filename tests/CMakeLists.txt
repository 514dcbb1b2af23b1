# Unit tests run without a GL context; *GLTest suites need one (llvmpipe is enough);
# integration tests start the real glserve on loopback; the browser test drives Chromium.
find_package(GTest REQUIRED)

# -O1 compiles the suites in about two thirds of -O3's time; under ASan (clang)
# -O0 halves it again, and the suites run as fast (the work is in the libraries).
set(GLSERVE_TEST_CODE_OPT "-O1" CACHE STRING "Optimisation of the test suites' own code (one flag)")
# These suites' own loops are their cost (brute-force distances, pixel
# comparisons, big frames built in the test): always -O1.
set_source_files_properties(
  unit/collision_test.cpp unit/fast_png_test.cpp unit/model_test.cpp unit/reference_renderer_test.cpp
  gl/model_reference_gl_test.cpp gl/independent_raycast_gl_test.cpp support/image_expect.cpp
  PROPERTIES COMPILE_OPTIONS $<$<NOT:$<CONFIG:Debug>>:-O1>)
set(GLSERVE_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
set(GLSERVE_TEST_OUTPUT_DIR "${CMAKE_BINARY_DIR}/test-output")

# glserve_test(<name> <source>... [LINK <library>...]): LINK defaults to server and reference;
# every suite links testing (generated shapes, frame differences) too.
function(glserve_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LINK")
  if(NOT arg_LINK)
    set(arg_LINK server reference)
  endif()
  list(APPEND arg_LINK testing)
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${arg_LINK} GTest::gtest GTest::gtest_main)
  # The suites' own code (assertions, fixtures) needs no -O3: what they exercise
  # is built as configured, their own code at GLSERVE_TEST_CODE_OPT.
  target_compile_options(${name} PRIVATE $<$<NOT:$<CONFIG:Debug>>:${GLSERVE_TEST_CODE_OPT}>)
  target_compile_definitions(${name} PRIVATE
    GLSERVE_TEST_DATA_DIR="${GLSERVE_TEST_DATA_DIR}"
    GLSERVE_TEST_OUTPUT_DIR="${GLSERVE_TEST_OUTPUT_DIR}"
    GLSERVE_BINARY="$<TARGET_FILE:glserve>")
  # One ctest test per suite (`ctest -R HttpModelsTest`; one test: the binary's --gtest_filter),
  # listed after each build as gtest_discover_tests does per test.
  set(suites "${CMAKE_CURRENT_BINARY_DIR}/${name}_suites.cmake")
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND "${CMAKE_COMMAND}" -D "EXE=$<TARGET_FILE:${name}>" -D "PREFIX=${name}" -D "OUT=${suites}" -D TIMEOUT=600
            -P "${CMAKE_CURRENT_SOURCE_DIR}/suites_as_tests.cmake"
    BYPRODUCTS "${suites}"
    VERBATIM)
  # A change to the script relinks, so the suite lists are written again.
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/suites_as_tests.cmake")
  set(include "${CMAKE_CURRENT_BINARY_DIR}/${name}_include.cmake")
  file(WRITE "${include}"
    "if(EXISTS [==[${suites}]==])\n  include([==[${suites}]==])\nelse()\n"
    "  add_test(${name}_NOT_BUILT ${name}_NOT_BUILT)\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${include}")
endfunction()

glserve_test(unit_tests
  unit/antialiasing_test.cpp
  unit/api_json_test.cpp
  unit/camera_test.cpp
  unit/closed_surface_test.cpp
  unit/clusters_test.cpp
  unit/collision_test.cpp
  unit/draw_order_test.cpp
  unit/feature_edges_test.cpp
  unit/encode_gate_test.cpp
  unit/fast_png_test.cpp
  unit/frame_error_test.cpp
  unit/frame_format_test.cpp
  unit/paper_mesh_test.cpp
  unit/ply_loader_test.cpp
  unit/stl_loader_test.cpp
  unit/tds_loader_test.cpp
  unit/jpeg_codec_test.cpp
  unit/loader_memory_test.cpp
  unit/lod_test.cpp
  unit/mip_chain_test.cpp
  unit/model_catalog_test.cpp
  unit/baked_model_test.cpp
  unit/model_samples_test.cpp
  unit/model_store_test.cpp
  unit/model_test.cpp
  unit/normal_map_test.cpp
  unit/phong_model_test.cpp
  unit/png_codec_test.cpp
  unit/reference_renderer_test.cpp
  unit/request_reader_test.cpp
  unit/texture_sampler_test.cpp)
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)  # the reference checksums
target_link_libraries(unit_tests PRIVATE PkgConfig::ZLIB nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)

# No server/: the shader mutants (scripts/shader-mutants.sh) build only what GL needs.
glserve_test(gl_tests
  gl/antialiasing_gl_test.cpp
  gl/auto_antialiasing_gl_test.cpp
  gl/collision_gl_test.cpp
  gl/context_gl_test.cpp
  gl/culling_gl_test.cpp
  gl/hard_cases_gl_test.cpp
  gl/lod_gl_test.cpp
  gl/model_reference_gl_test.cpp
  gl/model_render_gl_test.cpp
  gl/reference_gl_test.cpp
  gl/render_gl_test.cpp
  gl/target_cache_gl_test.cpp
  support/image_expect.cpp
  LINK renderer reference codec)

# The independent ray cast takes the server's request path (JSON -> view -> frame spec).
glserve_test(raycast_gl_tests
  gl/independent_raycast_gl_test.cpp
  support/image_expect.cpp)

add_test(NAME cli.help COMMAND glserve --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "Usage:")
add_test(NAME cli.bad_flag COMMAND glserve serve --workers zero)
set_tests_properties(cli.bad_flag PROPERTIES PASS_REGULAR_EXPRESSION "--workers wants a whole number")
add_test(NAME cli.bad_cache_max_age COMMAND glserve serve --cache-max-age -5)
set_tests_properties(cli.bad_cache_max_age PROPERTIES PASS_REGULAR_EXPRESSION "--cache-max-age wants a whole number in 0..31536000")
add_test(NAME cli.damaged_mesh COMMAND glserve render --mesh "${GLSERVE_TEST_DATA_DIR}/paper_house_damaged.json"
                                   --request "${GLSERVE_TEST_DATA_DIR}/empty_request.json" --out "${GLSERVE_TEST_OUTPUT_DIR}/never.png")
add_test(NAME cli.jpeg_needs_jpg_name COMMAND glserve render --request "${GLSERVE_TEST_DATA_DIR}/jpeg_request.json"
                                         --out "${GLSERVE_TEST_OUTPUT_DIR}/never.png")
set_tests_properties(cli.jpeg_needs_jpg_name PROPERTIES PASS_REGULAR_EXPRESSION "ends in .png but the request asks for")
set_tests_properties(cli.damaged_mesh PROPERTIES PASS_REGULAR_EXPRESSION "vertexPositions has 76 numbers, not a multiple of 3")
# glserve render --model: a sample renders; a hostile file fails with the loader's line (file, what, where).
add_test(NAME cli.model_renders COMMAND glserve render --model /usr/share/assimp/models/OBJ/spider.obj
                                   --request "${GLSERVE_TEST_DATA_DIR}/empty_request.json" --out "${CMAKE_BINARY_DIR}/cli_spider.png")
set_tests_properties(cli.model_renders PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*cli_spider.png \\(512x512, image/png")
add_test(NAME cli.model_refused COMMAND glserve render --model /usr/share/assimp/models/glTF2/IndexOutOfRange/IndexOutOfRange.gltf
                                   --request "${GLSERVE_TEST_DATA_DIR}/empty_request.json" --out "${GLSERVE_TEST_OUTPUT_DIR}/never.png")
set_tests_properties(cli.model_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "IndexOutOfRange.gltf: accessor 0 \\(indices of mesh 0 primitive 0\\): element 0 is 255, out of range")
add_test(NAME cli.model_limit COMMAND glserve render --model /usr/share/glmark2/models/bunny.obj --max-triangles 1000
                                 --request "${GLSERVE_TEST_DATA_DIR}/empty_request.json" --out "${GLSERVE_TEST_OUTPUT_DIR}/never.png")
set_tests_properties(cli.model_limit PROPERTIES PASS_REGULAR_EXPRESSION "over the limit of 1000 triangles")

glserve_test(http_tests
  integration/antialiasing_http_test.cpp
  integration/caching_http_test.cpp
  integration/contract_http_test.cpp
  integration/contract_proxy_test.cpp
  integration/formats_http_test.cpp
  integration/hostile_test.cpp
  integration/http_test.cpp
  integration/lod_http_test.cpp
  integration/models_http_test.cpp
  integration/raw_client.cpp
  integration/replicas_http_test.cpp
  integration/server_process.cpp
  integration/service_http_test.cpp
  integration/upload_http_test.cpp
  integration/wire_test.cpp)
target_link_libraries(http_tests PRIVATE PkgConfig::HTTPLIB)
target_include_directories(http_tests PRIVATE integration)
target_compile_definitions(http_tests PRIVATE GLSERVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(http_tests glserve)

# The viewer in Debian's Chromium, WebGL off (./test installs chromium and playwright-core).
option(GLSERVE_BROWSER_TESTS "Run the Chromium test of the viewer page" ON)
if(GLSERVE_BROWSER_TESTS)
  find_program(NODE_EXECUTABLE node REQUIRED)
  # ModelReferenceGLTest packs samples with gltfpack (tests/gltfpack, pinned) and draws the copies.
  target_compile_definitions(gl_tests PRIVATE GLSERVE_NODE="${NODE_EXECUTABLE}"
    GLSERVE_GLTFPACK="${CMAKE_CURRENT_SOURCE_DIR}/gltfpack/node_modules/gltfpack/cli.js")
  # The deployment: deploy/kubernetes/ against the Kubernetes schemas (tests/deploy, pinned
  # kubernetes-models), the Containerfile's packages from scripts/packages.txt, glserve's libraries in it.
  add_test(NAME deploy.manifests
           COMMAND "${NODE_EXECUTABLE}" deploy.test.mjs "$<TARGET_FILE:glserve>"
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/deploy")
  set_tests_properties(deploy.manifests PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "[1-9][0-9]* passed, 0 failed")
  add_test(NAME browser.viewer
           COMMAND "${NODE_EXECUTABLE}" viewer.test.mjs "$<TARGET_FILE:glserve>" "${GLSERVE_TEST_OUTPUT_DIR}"
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/browser")
  set_tests_properties(browser.viewer PROPERTIES TIMEOUT 180 PASS_REGULAR_EXPRESSION "[1-9][0-9]* passed, 0 failed")
  # The contract: docs/openapi.yaml must pass @redocly/cli's lint (tests/contract, pinned) with no error or warning.
  add_test(NAME contract.openapi_lint
           COMMAND "${NODE_EXECUTABLE}" node_modules/@redocly/cli/bin/cli.js lint --config redocly.yaml
                   "${PROJECT_SOURCE_DIR}/docs/openapi.yaml"
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/contract")
  set_tests_properties(contract.openapi_lint PROPERTIES TIMEOUT 120 ENVIRONMENT "REDOCLY_TELEMETRY=off;REDOCLY_SUPPRESS_UPDATE_NOTICE=true"
                       PASS_REGULAR_EXPRESSION "Your API description is valid" FAIL_REGULAR_EXPRESSION "[0-9]+ warnings?|error")
endif()

# The ETag's render version follows every source that decides a frame's bytes.
add_test(NAME etag.render_version_follows_the_sources
  COMMAND "${CMAKE_COMMAND}" "-DSCRIPT=${PROJECT_SOURCE_DIR}/cmake/render_version_script.cmake"
          "-DLIST=${PROJECT_BINARY_DIR}/server/generated/render_version.h.inputs" "-DROOT=${PROJECT_SOURCE_DIR}"
          "-DHEADER=${PROJECT_BINARY_DIR}/server/generated/render_version.h"
          "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/render-version-test" -P "${CMAKE_CURRENT_SOURCE_DIR}/render_version_test.cmake")
