# codec: image bytes (PNG, JPEG), and the texture decoder handed to model/; CPU only, no GL.
add_library(codec
  fast_png.cpp
  image_decode.cpp
  jpeg_codec.cpp
  png_checksum.cpp
  png_codec.cpp
  png_deflate.cpp
  png_filters.cpp
  png_huffman.cpp)
target_include_directories(codec PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(codec
  PUBLIC model
  PRIVATE PkgConfig::LIBPNG PkgConfig::LIBDEFLATE PkgConfig::TURBOJPEG)
