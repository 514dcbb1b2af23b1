// Evidence, not a shipped target: libFuzzer harness for Debian's tinyobjloader
// 2.0.0~rc10, compiled from its header so ASan sees its reads (the .so is not
// instrumented). Input: an OBJ, then "\n#MTL\n", then the MTL its mtllib reads.
// Build and run (apt-get install libtinyobjloader-dev first: setup.sh no longer does):
//   clang++-14 -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined fuzz_tinyobjloader_rc10.cpp -o fuzz_tinyobj
//   ./fuzz_tinyobj -max_total_time=600 corpus/
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string input(reinterpret_cast<const char*>(data), size);
    const std::size_t split = input.find("\n#MTL\n");
    std::istringstream obj(input.substr(0, split));
    std::istringstream mtl(split == std::string::npos ? std::string() : input.substr(split + 6));
    tinyobj::MaterialStreamReader materials(mtl);
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> mats;
    std::string warn, err;
    // triangulate = true, as a renderer would ask: the polygon triangulation
    // reads vertex positions through the face's indices.
    tinyobj::LoadObj(&attrib, &shapes, &mats, &warn, &err, &obj, &materials, true);
    return 0;
}
