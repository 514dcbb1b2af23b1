// tinygltf's implementation, compiled here from Debian's header (not its .so): without stb_image
// (images are decoded by codec/ through ModelLoadOptions::decodeImage) and without file access (every
// read goes through our callbacks, confined to the model's folder), and instrumented with the
// sanitizers like our own code when a sanitizer preset builds it. The defines come from CMake.
#include <fstream>  // tinygltf 2.7 writes with std::ofstream even under TINYGLTF_NO_FS, without including it

#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
