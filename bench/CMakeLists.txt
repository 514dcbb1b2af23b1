# Benchmarks: programs that print and write numbers; none of them pass or fail on timing.
add_executable(glserve-accuracy accuracy_bench.cpp)
target_link_libraries(glserve-accuracy PRIVATE renderer Threads::Threads)

add_executable(glserve-png png_bench.cpp)
target_link_libraries(glserve-png PRIVATE renderer)

add_executable(glserve-ceiling ceiling_bench.cpp)
target_link_libraries(glserve-ceiling PRIVATE renderer)
