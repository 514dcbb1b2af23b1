# codec: image bytes (PNG, JPEG); CPU only, no GL.
add_library(codec
  jpeg_codec.cpp
  png_codec.cpp
  png_deflate.cpp)
target_include_directories(codec PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(codec
  PUBLIC model
  PRIVATE PkgConfig::LIBPNG PkgConfig::LIBDEFLATE PkgConfig::TURBOJPEG)
