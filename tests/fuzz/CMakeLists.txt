# libFuzzer targets (the `fuzz` preset: clang with -fsanitize=fuzzer-no-link,address,undefined).
foreach(target fuzz_request fuzz_wire fuzz_mesh fuzz_png fuzz_fast_png fuzz_gltf fuzz_obj fuzz_stl fuzz_ply fuzz_3ds fuzz_baked)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE server)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
