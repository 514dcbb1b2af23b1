# Benchmarks: programs that print and write numbers; none of them pass or fail on timing.
add_executable(glserve-accuracy accuracy_bench.cpp)
target_link_libraries(glserve-accuracy PRIVATE renderer reference codec Threads::Threads)

add_executable(glserve-png png_bench.cpp)
target_link_libraries(glserve-png PRIVATE codec renderer reference)

add_executable(glserve-ceiling ceiling_bench.cpp)
target_link_libraries(glserve-ceiling PRIVATE renderer reference codec)

add_executable(glserve-formats formats_bench.cpp)
target_link_libraries(glserve-formats PRIVATE codec renderer model)

add_executable(glserve-antialiasing antialiasing_bench.cpp)
target_link_libraries(glserve-antialiasing PRIVATE renderer reference codec Threads::Threads testing)

add_executable(glserve-models models_bench.cpp)
target_link_libraries(glserve-models PRIVATE renderer codec)

add_executable(glserve-lod lod_bench.cpp)
target_link_libraries(glserve-lod PRIVATE renderer reference codec testing)

add_executable(glserve-collision collision_bench.cpp)
target_link_libraries(glserve-collision PRIVATE server codec testing)

add_executable(glserve-stl stl_bench.cpp)
target_link_libraries(glserve-stl PRIVATE model)

add_executable(glserve-bake bake_bench.cpp)
target_link_libraries(glserve-bake PRIVATE store codec renderer model)
