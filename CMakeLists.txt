cmake_minimum_required(VERSION 3.25)
project(glserve VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GLSERVE_BUILD_TESTS "Build the test suites" ON)
option(GLSERVE_BUILD_BENCH "Build the benchmarks" ON)
option(GLSERVE_BUILD_FUZZERS "Build the libFuzzer targets (clang; the fuzz preset)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)

# ccache where installed (scripts/setup.sh installs it): a second tree of the
# same flags (the shader mutants' build/mutants) and a rebuild after a branch
# switch reuse what the release tree compiled. Paths under the source root are
# hashed relative to it, so the trees' different folders still match.
find_program(GLSERVE_CCACHE ccache)
if(GLSERVE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CMAKE_COMMAND}" -E env "CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}" "${GLSERVE_CCACHE}")
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(YAMLCPP REQUIRED IMPORTED_TARGET yaml-cpp)  # docs/openapi.yaml served as JSON
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(meshoptimizer 0.18 REQUIRED)  # Debian libmeshoptimizer-dev: LOD chains (model/lod.cpp)
find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SHA-256: model ids, baked-file checksums (store/)

include(cmake/EmbedFiles.cmake)
include(cmake/RenderVersion.cmake)

add_subdirectory(model)
add_subdirectory(renderer)
add_subdirectory(reference)
add_subdirectory(codec)
add_subdirectory(store)
add_subdirectory(server)
add_subdirectory(testing)

if(GLSERVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GLSERVE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GLSERVE_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
