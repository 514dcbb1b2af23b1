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
# In the fuzzing tree (the asan preset) the fast encoder's per-byte loops spent
# over half their time in libFuzzer's comparison callbacks, which only help a
# fuzzer guess the magic values of a parser: an encoder parses nothing. Without
# them fuzz_fast_png runs an input in a fraction of the time.
if(CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  set_source_files_properties(fast_png.cpp png_filters.cpp png_huffman.cpp png_deflate.cpp
    PROPERTIES COMPILE_OPTIONS "-fno-sanitize-coverage=trace-cmp")
endif()
